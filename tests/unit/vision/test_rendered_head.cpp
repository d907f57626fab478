// The HDTM on rendered heads (sim::HeadRenderer) textured from the packaged portraits: where the
// landmarks land against the vertices they stand for, and the pose of mirrored heads.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "eyecontact/sim/head_benchmark.hpp"
#include "eyecontact/sim/head_renderer.hpp"
#include "eyecontact/sim/rendered_cameras.hpp"
#include "eyecontact/core/embedded_configs.hpp"
#include "eyecontact/vision/face_analyzer.hpp"
#include "eyecontact/vision/head_pose.hpp"
#include "photos.hpp"

namespace eyecontact::vision {
namespace {

class RenderedHead : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    analyzer_ = std::make_unique<FaceAnalyzer>(AnalyzerOptions{});
    auto t = sim::texture_from_photo(*analyzer_, "grace_hopper", photos::load(photos::kGraceHopper));
    ASSERT_TRUE(t.has_value());
    texture_ = std::make_unique<sim::FaceTexture>(std::move(*t));
  }
  static void TearDownTestSuite() {
    analyzer_.reset();
    texture_.reset();
  }
  static std::unique_ptr<FaceAnalyzer> analyzer_;
  static std::unique_ptr<sim::FaceTexture> texture_;
};
std::unique_ptr<FaceAnalyzer> RenderedHead::analyzer_;
std::unique_ptr<sim::FaceTexture> RenderedHead::texture_;

TEST_F(RenderedHead, DiagnoseLandmarks) {
  const CameraIntrinsics k = CameraIntrinsics::from_hfov(640, 480, deg_to_rad(60.0));
  sim::HeadRenderer r(640, 480, k);
  cv::Mat img;
  for (double yaw : {0.0, -30.0, -45.0}) {
    const HeadPose truth = pose_from_camera_angles(Eigen::Vector3d(1.0, 0, 0), deg_to_rad(yaw), 0, 0);
    r.render(*texture_, truth.rotation, truth.position_m, sim::RenderLook::flat(), img);
    const auto faces = analyzer_->analyze(img, k);
    ASSERT_FALSE(faces.empty());
    const FaceResult& f = faces.front();
    std::cout << fmt::format("yaw {}: est yaw {:.1f} pitch {:.1f} roll {:.1f} reproj {:.2f}\n", yaw,
                             rad_to_deg(f.pose.yaw_rad), rad_to_deg(f.pose.pitch_rad),
                             rad_to_deg(f.pose.roll_rad), f.pose.reprojection_px);
    {
      const cv::Rect2f b = analyzer_->landmark_box(f.detection);
      cv::Point2f c(0, 0);
      for (int i = 17; i < 68; ++i) c += f.landmarks[i];
      c *= 1.0f / 51.0f;
      cv::Point2f cv(0, 0);
      for (const ModelPoint& p : dlib68_model_points())
        cv += cv::Point2f(r.project(sim::FaceMesh::landmark_vertex(p.index), truth.rotation, truth.position_m));
      cv *= 1.0f / 16.0f;
      std::cout << fmt::format("  box {:.1f},{:.1f} {:.1f}x{:.1f}; inner centroid rel ({:.3f},{:.3f}); rigid vertex centroid rel ({:.3f},{:.3f})\n",
        b.x, b.y, b.width, b.height, (c.x - b.x) / b.width, (c.y - b.y) / b.height, (cv.x - b.x) / b.width, (cv.y - b.y) / b.height);
    }
    for (const ModelPoint& p : dlib68_model_points()) {
      const int v = sim::FaceMesh::landmark_vertex(p.index);
      const cv::Point2d q = r.project(v, truth.rotation, truth.position_m);
      const cv::Point2f l = f.landmarks[p.index];
      std::cout << fmt::format("  lm {:2d} v{:3d}: dlib ({:.1f},{:.1f}) vertex ({:.1f},{:.1f}) d=({:+.1f},{:+.1f}) model-vertex gap {:.4f}\n",
                               p.index, v, l.x, l.y, q.x, q.y, l.x - q.x, l.y - q.y,
                               (p.head_m - sim::FaceMesh::vertex_head_m(v)).norm());
    }
  }
}

// The simulated lab's rendered cameras: the person camera's HDTM finds the seated participant's
// head where it is; the forehead camera's FDM sees a frontal face when the participant looks at
// MR, and none when they look at a painting.
TEST(RenderedCameras, TheRealHdtmAndFdmSeeTheRenderedParticipant) {
  const Config c = parse_config(embedded::kSimYaml, std::string(embedded::kSimName));
  sim::RenderedCameras cams(c, 1);
  sim::ParticipantState p;
  p.head_x_m = c.sim.person.x_m;
  p.head_y_m = c.sim.person.y_m;
  p.head_z_m = c.frames.camera_height_m;
  const Pose2& mr = c.frames.robot_head;
  // MR's pan frame turned toward the participant; the forehead camera on it.
  const double to_person = std::atan2(p.head_y_m - mr.y_m, p.head_x_m - mr.x_m);
  const Pose3 forehead = Pose3::from_ypr(Eigen::Vector3d(mr.x_m, mr.y_m, c.frames.robot_head_height_m),
                                         to_person, 0.0, 0.0);
  // Looking at MR.
  p.head_yaw_rad = std::atan2(mr.y_m - p.head_y_m, mr.x_m - p.head_x_m);
  p.head_pitch_rad = 0.0;
  EXPECT_TRUE(cams.forehead_camera(p, forehead));
  // Looking at the person camera (frames.camera), 40° to the side of MR, and up 10°.
  p.head_yaw_rad = kPi;
  p.head_pitch_rad = deg_to_rad(10.0);
  EXPECT_FALSE(cams.forehead_camera(p, forehead));
  HeadObservation o;
  for (int i = 0; i < 10; ++i) o = cams.person_camera(p, from_seconds(i / 30.0));
  ASSERT_TRUE(o.visible);
  EXPECT_NEAR(rad_to_deg(angle_diff(o.yaw_rad, p.head_yaw_rad)), 0.0, 6.0);
  // The rendered benchmark's frontal pitch bias at this distance is +5–7° (docs/vision.md).
  EXPECT_NEAR(rad_to_deg(o.pitch_rad - p.head_pitch_rad), 0.0, 9.0);
  // The head's place: the eyes, within a few centimetres (the model origin's offset removed).
  const Eigen::Vector3d eyes =
      Eigen::Vector3d(o.x_m, o.y_m, o.z_m) +
      Pose3::from_ypr(Eigen::Vector3d::Zero(), o.yaw_rad, o.pitch_rad, 0.0).transform.linear() *
          sim::eyes_in_head_frame_m();
  EXPECT_LT((eyes - p.head_position()).norm(), 0.08);
}

}  // namespace
}  // namespace eyecontact::vision
