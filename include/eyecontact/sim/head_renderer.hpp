#pragma once
// The rendered participant: a head whose pose is known exactly, drawn as the person camera sees
// it, so the robot's own vision code (the HDTM: detector, landmarks, PnP) can be measured against
// exact truth and run in the simulated loop.
//
// The face is MediaPipe's canonical face mesh (468 vertices, 898 triangles, with texture
// coordinates; Apache-2.0, src/sim/canonical_face_mesh.inc), textured from a portrait: the
// portrait's 68 landmarks are matched to their mesh vertices in the mesh's texture (UV) space and
// every vertex gets its portrait position from a piecewise-affine warp of that matching. Behind
// the face sits a simple head (an ellipsoid, hair above and behind) and a neck (a cylinder), so a
// profile has an outline. Drawn with a z-buffer and perspective-correct interpolation through
// pinhole intrinsics; lighting (ambient + one Lambertian light), background, blur and sensor noise
// come from a RenderLook, which varies by seed.
//
// The geometry is the PnP model's: the head frame (x out of the face, y to the person's left,
// z up; origin the mesh's) is the one solve_pose_68 estimates, so a rendered pose is the ground
// truth of the pose the HDTM should find. Pixel centres are at integer coordinates (OpenCV's
// convention), so a vertex projects where cv::projectPoints puts it.
//
// Deterministic: an image is a function of (texture, pose, look). Not thread-safe (buffers are
// reused: no allocation per frame after the first at a size); one renderer per thread.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "eyecontact/vision/types.hpp"

namespace eyecontact::sim {

// The canonical mesh.
struct FaceMesh {
  static int vertex_count();
  static int triangle_count();
  // Vertex i in the head frame (metres).
  static Eigen::Vector3d vertex_head_m(int i);
  // Its texture coordinate (u right, v down, 0..1).
  static cv::Point2f vertex_uv(int i);
  static std::array<int, 3> triangle(int t);
  // The vertex at the mirror-image position (the mesh is exactly left-right symmetric).
  static int mirror_vertex(int i);
  // The mesh vertex of each of the 68 iBUG landmarks (dlib's layout); the rigid points are the
  // ones solve_pose_68 uses.
  static int landmark_vertex(int landmark);
};

// A portrait on the mesh: where each vertex is in the image.
struct FaceTexture {
  std::string name;
  cv::Mat image;                       // 8-bit BGR
  std::vector<cv::Point2f> vertex_px;  // per vertex, its position in `image`
  cv::Vec3f skin_bgr{150, 170, 200};   // the head and neck, outside the mesh
  cv::Vec3f hair_bgr{40, 50, 60};

  // From a portrait and its 68 landmarks (iBUG layout, e.g. dlib's fit). Skin colour from the
  // cheeks, hair colour from above the brows' middle.
  static FaceTexture from_portrait(std::string name, const cv::Mat& bgr,
                                   const std::array<cv::Point2f, 68>& landmarks);
  // The mesh's own texture layout, `size` pixels square: vertex i at uv × size. For tests.
  static FaceTexture uv_layout(cv::Mat image);
  // The mirror-image person (image flipped, vertices swapped with their mirrors).
  FaceTexture mirrored() const;
};

// What varies between frames besides the pose.
struct RenderLook {
  cv::Vec3f background_top_bgr{110, 115, 120}, background_bottom_bgr{70, 75, 80};
  int background_boxes = 0;                  // random rectangles (shelves, posters)
  Eigen::Vector3d light_dir_body{1, 0, 0};   // toward the light, camera body frame
  double ambient = 1.0, diffuse = 0.0;       // shade = ambient + diffuse·max(0, n·l)
  double blur_sigma_px = 0.0;
  double noise_sigma = 0.0;                  // sensor noise, grey levels (SD)
  std::uint64_t seed = 0;                    // background boxes
  std::uint64_t noise_seed = 0;              // sensor noise (a video: one per frame)

  // Flat: the texture as it is, plain background, no blur, no noise (exact tests).
  static RenderLook flat();
  // A random look: light from the front half-space, ambient 0.45–0.75, diffuse 0.3–0.6,
  // background colours and 0–6 boxes, blur 0–1.2 px, noise 1–5 grey levels.
  static RenderLook random(std::uint64_t seed);
  // The mirror image of this look (light from the other side; background boxes mirrored).
  RenderLook mirrored() const;
};

class HeadRenderer {
 public:
  HeadRenderer(int width_px, int height_px, const vision::CameraIntrinsics& k);

  // Draws the head with `rotation` (head axes in the camera body frame) and `position_m` (the
  // head frame's origin in the camera body frame) into `out` (8-bit BGR, width × height).
  void render(const FaceTexture& texture, const Eigen::Matrix3d& rotation,
              const Eigen::Vector3d& position_m, const RenderLook& look, cv::Mat& out);

  // Where the camera model puts vertex i of a head at this pose (pixels), and its depth (m).
  cv::Point2d project(int vertex, const Eigen::Matrix3d& rotation,
                      const Eigen::Vector3d& position_m, double* depth_m = nullptr) const;
  // Whether vertex i was drawn in the last render: its pixel was drawn by the face mesh at its
  // depth (not occluded, not on a culled, turned-away triangle).
  bool visible_in_last(int vertex) const;
  // The cosine between vertex i's normal and its line of sight in the last render (1: facing
  // the camera squarely, 0: grazing, < 0: turned away).
  double facing_in_last(int vertex) const;

  int width() const { return width_; }
  int height() const { return height_; }
  const vision::CameraIntrinsics& intrinsics() const { return k_; }

 private:
  void draw_background(const RenderLook& look);
  void draw_quadric(const FaceTexture& texture, const Eigen::Matrix3d& r,
                    const Eigen::Vector3d& t, const RenderLook& look, bool neck);
  void draw_mesh(const FaceTexture& texture, const RenderLook& look);

  int width_, height_;
  vision::CameraIntrinsics k_;
  cv::Mat3f color_;  // linear BGR, 0..255
  cv::Mat1f depth_;  // camera z (m); +inf where nothing is drawn
  cv::Mat3f noise_;
  cv::Mat1b from_mesh_;  // 1 where the face mesh drew the pixel
  // Per vertex, the last render's projection.
  std::vector<cv::Point2d> screen_;
  std::vector<double> z_;
  std::vector<Eigen::Vector3d> normal_body_;
  Eigen::Matrix3d last_r_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d last_t_ = Eigen::Vector3d::Zero();
};

}  // namespace eyecontact::sim
