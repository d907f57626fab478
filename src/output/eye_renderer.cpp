#include "eyecontact/output/eye_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace eyecontact::output {

namespace {

// Anti-aliasing: how much of a pixel lies inside an edge at signed distance `inside_px` (> 0
// inside), for a one-pixel-wide transition.
inline float coverage(float inside_px) { return std::clamp(inside_px + 0.5f, 0.0f, 1.0f); }

struct Rgb {
  float b, g, r;
};
inline Rgb rgb(const cv::Scalar& s) {
  return {static_cast<float>(s[0]), static_cast<float>(s[1]), static_cast<float>(s[2])};
}
inline Rgb mix(const Rgb& a, const Rgb& b, float t) {
  return {a.b + (b.b - a.b) * t, a.g + (b.g - a.g) * t, a.r + (b.r - a.r) * t};
}
inline std::uint8_t to_u8(float v) {
  return static_cast<std::uint8_t>(std::clamp(v + 0.5f, 0.0f, 255.0f));
}

}  // namespace

EyeRenderer::EyeRenderer(const EyeRendererParams& params) : params_(params) {
  if (params.width_px < 16 || params.height_px < 16)
    throw std::invalid_argument("EyeRenderer: frame must be at least 16 × 16 pixels");
  const double w = params.width_px;
  const double h = params.height_px;
  // Two eyes at a quarter of the width from the centre; as large as fits with a margin.
  const double radius = std::min(0.2 * w, 0.42 * h);
  for (int i = 0; i < 2; ++i) {
    EyeLayout& e = eyes_[i];
    e.centre = {(w - 1.0) / 2.0 + (i == 0 ? -0.25 : 0.25) * w, (h - 1.0) / 2.0};
    e.radius_px = radius;
    e.iris_radius_px = params.iris_ratio * radius;
    e.travel_px = radius * (1.0 - params.rim_ratio) - e.iris_radius_px;
  }
}

cv::Point2d EyeRenderer::iris_offset_px(double gaze_pan_rad, double gaze_tilt_rad) const {
  const double lim = params_.max_eye_turn_rad;
  const double pan = std::clamp(std::isfinite(gaze_pan_rad) ? gaze_pan_rad : 0.0, -lim, lim);
  const double tilt = std::clamp(std::isfinite(gaze_tilt_rad) ? gaze_tilt_rad : 0.0, -lim, lim);
  // The iris on a spherical eyeball turned by pan, then tilt: its centre projects to
  // (sin pan · cos tilt, sin tilt) of the travel. Never farther than the travel.
  const double travel = eyes_[0].travel_px;
  double x = travel * std::sin(pan) * std::cos(tilt) * (params_.mirror ? -1.0 : 1.0);
  double y = -travel * std::sin(tilt);
  const double n = std::hypot(x, y);
  if (n > travel) {
    x *= travel / n;
    y *= travel / n;
  }
  return {x, y};
}

double EyeRenderer::lid_edge_y_px(int eye, double closure) const {
  const EyeLayout& e = layout(eye);
  const double c = std::clamp(std::isfinite(closure) ? closure : 0.0, 0.0, 1.0);
  return e.centre.y - e.radius_px + c * 2.0 * e.radius_px;
}

void EyeRenderer::render(const EyePose& pose, cv::Mat& out) const {
  out.create(params_.height_px, params_.width_px, CV_8UC3);  // no-op when already this size
  // A plain fill: Mat::setTo(Scalar) allocates a small buffer on every call.
  const cv::Vec3b bg(to_u8(static_cast<float>(params_.background[0])),
                     to_u8(static_cast<float>(params_.background[1])),
                     to_u8(static_cast<float>(params_.background[2])));
  for (int y = 0; y < out.rows; ++y) {
    auto* row = out.ptr<cv::Vec3b>(y);
    std::fill(row, row + out.cols, bg);
  }
  const cv::Point2d offset = iris_offset_px(pose.gaze_pan_rad, pose.gaze_tilt_rad);
  for (const EyeLayout& e : eyes_) render_eye(e, e.centre + offset, pose.closure, out);
}

void EyeRenderer::render_eye(const EyeLayout& e, const cv::Point2d& iris_centre, double closure,
                             cv::Mat& out) const {
  const float cx = static_cast<float>(e.centre.x);
  const float cy = static_cast<float>(e.centre.y);
  const float radius = static_cast<float>(e.radius_px);
  const float rim_inner = radius * (1.0f - static_cast<float>(params_.rim_ratio));
  const float iris_r = static_cast<float>(e.iris_radius_px);
  const float pupil_r = static_cast<float>(params_.pupil_ratio * e.radius_px);
  const float ix = static_cast<float>(iris_centre.x);
  const float iy = static_cast<float>(iris_centre.y);
  // Light from the upper left: the highlight sits up-left of the pupil.
  const float hx = ix - 0.38f * iris_r;
  const float hy = iy - 0.38f * iris_r;
  const float highlight_r = 0.17f * iris_r;
  const float lid_y = static_cast<float>(lid_edge_y_px(0, closure) - e.centre.y) + cy;
  const bool lid_down = closure > 0.0;
  // The lash line is the lid's lower edge, drawn on the lid side so lid + lash cover exactly
  // the eye above lid_y.
  const float lash_w = std::max(2.0f, 0.05f * radius);

  const Rgb background = rgb(params_.background);
  const Rgb sclera = rgb(params_.sclera);
  const Rgb rim = rgb(params_.rim);
  const Rgb iris_in = rgb(params_.iris);
  const Rgb iris_out = rgb(params_.iris_edge);
  const Rgb pupil = rgb(params_.pupil);
  const Rgb highlight = rgb(params_.highlight);
  const Rgb lid = rgb(params_.lid);
  const Rgb lash = rgb(params_.lid_edge);

  const int x0 = std::max(0, static_cast<int>(std::floor(cx - radius - 1.0f)));
  const int x1 = std::min(out.cols - 1, static_cast<int>(std::ceil(cx + radius + 1.0f)));
  const int y0 = std::max(0, static_cast<int>(std::floor(cy - radius - 1.0f)));
  const int y1 = std::min(out.rows - 1, static_cast<int>(std::ceil(cy + radius + 1.0f)));
  for (int y = y0; y <= y1; ++y) {
    auto* row = out.ptr<cv::Vec3b>(y);
    const float fy = static_cast<float>(y);
    const float dy = fy - cy;
    const float idy = fy - iy;
    const float lid_cover = lid_down ? coverage(lid_y - fy) : 0.0f;
    const float lash_cover =
        lid_down ? std::min(lid_cover, coverage(fy - (lid_y - lash_w))) : 0.0f;
    for (int x = x0; x <= x1; ++x) {
      const float fx = static_cast<float>(x);
      const float dx = fx - cx;
      const float d = std::sqrt(dx * dx + dy * dy);
      const float disc = coverage(radius - d);
      if (disc <= 0.0f) continue;
      Rgb c = sclera;
      const float idx = fx - ix;
      const float di2 = idx * idx + idy * idy;
      if (di2 < (iris_r + 1.0f) * (iris_r + 1.0f)) {
        const float di = std::sqrt(di2);
        const float t = std::clamp((di - pupil_r) / (iris_r - pupil_r), 0.0f, 1.0f);
        c = mix(c, mix(iris_in, iris_out, t * t), coverage(iris_r - di));
        c = mix(c, pupil, coverage(pupil_r - di));
        const float hdx = fx - hx;
        const float hdy = fy - hy;
        c = mix(c, highlight, coverage(highlight_r - std::sqrt(hdx * hdx + hdy * hdy)));
      }
      if (lid_down) {
        c = mix(c, lid, lid_cover);
        c = mix(c, lash, lash_cover);
      }
      c = mix(c, rim, coverage(d - rim_inner));
      c = mix(background, c, disc);
      row[x] = cv::Vec3b(to_u8(c.b), to_u8(c.g), to_u8(c.r));
    }
  }
}

}  // namespace eyecontact::output
