#pragma once
// EyeRenderer: the EBM's pair of CG eyes (paper §4.3) drawn into a cv::Mat — the functional
// core of the eye display. Pure: the same EyePose always gives the same pixels; no clock, no
// thread, no window. render() reuses the caller's Mat (allocated on the first call only) and
// allocates nothing per frame (measured in tests/unit/output/test_eye_renderer.cpp).
//
// Layout: two round eyes side by side on black (the projector lights only the eyes on the mask).
// Each eye: a sclera disc with a dark rim, an iris with a pupil and a highlight, and an upper
// eyelid in skin colour that comes down to cover `closure` of the eye's height (0 open … 1
// closed). Edges are anti-aliased (coverage from the exact distance to each edge).
//
// Gaze: pan/tilt of the gaze relative to the head, radians, the room-frame conventions: pan > 0
// looks toward the robot's left, tilt > 0 up. Seen by the person facing the robot, the robot's
// left is on the person's right, so pan > 0 moves the irises to +x in the image (unless
// `mirror`, for rear projection), tilt > 0 moves them up (−y). The eyeball is a sphere: the iris
// centre moves by travel·sin(angle), angles clamped to ±max_eye_turn_rad (paper Table 1: ±90°),
// and the offset never leaves the eye (travel = eye radius − iris radius − rim).

#include <opencv2/core.hpp>

#include "eyecontact/core/geometry.hpp"

namespace eyecontact::output {

struct EyeRendererParams {
  int width_px = 640;
  int height_px = 360;
  double max_eye_turn_rad = deg_to_rad(90.0);
  bool mirror = false;
  // Proportions (of the eye radius).
  double iris_ratio = 0.46;
  double pupil_ratio = 0.20;
  double rim_ratio = 0.045;
  // Colours, BGR.
  cv::Scalar background{0, 0, 0};
  cv::Scalar sclera{238, 242, 246};
  cv::Scalar rim{55, 55, 60};
  cv::Scalar iris{70, 95, 120};      // hazel-brown at its inner edge…
  cv::Scalar iris_edge{25, 40, 60};  // …darker at its outer edge
  cv::Scalar pupil{10, 10, 12};
  cv::Scalar highlight{250, 250, 250};
  cv::Scalar lid{140, 172, 212};     // skin
  cv::Scalar lid_edge{100, 130, 175};  // the crease along the lid's edge
};

struct EyePose {
  double gaze_pan_rad = 0.0;
  double gaze_tilt_rad = 0.0;
  double closure = 0.0;  // eyelid closure 0 … 1
};

// Where an eye is drawn (pixels; centre of pixel (0,0) is (0,0)).
struct EyeLayout {
  cv::Point2d centre;
  double radius_px = 0.0;       // sclera radius, rim included
  double iris_radius_px = 0.0;
  double travel_px = 0.0;       // the largest iris offset from the centre
};

class EyeRenderer {
 public:
  explicit EyeRenderer(const EyeRendererParams& params = {});

  // Draws both eyes into out (CV_8UC3, height_px × width_px; (re)allocated only when out has
  // another size or type).
  void render(const EyePose& pose, cv::Mat& out) const;

  const EyeRendererParams& params() const { return params_; }
  // eye 0 is on the image's left, eye 1 on its right.
  const EyeLayout& layout(int eye) const { return eyes_[eye == 0 ? 0 : 1]; }
  // The iris centre offset from the eye centre, pixels (+x right, +y down), for this gaze.
  cv::Point2d iris_offset_px(double gaze_pan_rad, double gaze_tilt_rad) const;
  // The image row of the eyelid's edge for this closure (all eyes share it).
  double lid_edge_y_px(int eye, double closure) const;

 private:
  void render_eye(const EyeLayout& eye, const cv::Point2d& iris_centre, double closure,
                  cv::Mat& out) const;

  EyeRendererParams params_;
  EyeLayout eyes_[2];
};

}  // namespace eyecontact::output
