#include "eyecontact/vision/pose_regressor.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/vision/head_pose.hpp"
#include "eyecontact/vision/landmarks.hpp"

namespace eyecontact::vision {

namespace {

constexpr int kLandmarkBase = 0;
constexpr int kKeypointBase = kPoseFeatureKeypoints;
constexpr int kBoxBase = kPoseFeatureBox;
constexpr int kPoseBase = kPoseFeatureFitPose;
constexpr std::array<int, kBlazeKeypoints> kKeypointMirror{1, 0, 2, 3, 5, 4};
constexpr const char* kMagic = "eyecontact-pose-mlp 1";

cv::Point2d mean_of(const std::array<cv::Point2f, 68>& l, int from, int to) {
  cv::Point2d c(0, 0);
  for (int i = from; i <= to; ++i) c += cv::Point2d(l[static_cast<std::size_t>(i)]);
  return c * (1.0 / (to - from + 1));
}

}  // namespace

std::optional<PoseFeatures> pose_features(const FaceBox& face,
                                          const std::array<cv::Point2f, 68>& landmarks,
                                          const HeadPose& fit, const HeadPose& keypoint_pose) {
  const cv::Point2d c = mean_of(landmarks, 0, 67);
  double sq = 0.0;
  for (const cv::Point2f& p : landmarks) {
    const cv::Point2d d = cv::Point2d(p) - c;
    sq += d.dot(d);
  }
  const double spread = std::sqrt(sq / 68.0);
  if (!(spread > 1e-3) || !std::isfinite(spread)) return std::nullopt;
  const cv::Point2d eye_line = mean_of(landmarks, 42, 47) - mean_of(landmarks, 36, 41);
  PoseFeatures f;
  f.eye_roll_rad = std::atan2(-eye_line.y, eye_line.x);
  const double cr = std::cos(f.eye_roll_rad), sr = std::sin(f.eye_roll_rad);
  // Image point -> centred, scaled, image-y-up, eye line level.
  const auto put = [&](int at, cv::Point2d p) {
    const double x = (p.x - c.x) / spread, y = -(p.y - c.y) / spread;
    f.x(at) = cr * x + sr * y;
    f.x(at + 1) = -sr * x + cr * y;
  };
  for (int i = 0; i < 68; ++i) put(kLandmarkBase + 2 * i, cv::Point2d(landmarks[static_cast<std::size_t>(i)]));
  for (int i = 0; i < static_cast<int>(kBlazeKeypoints); ++i)
    put(kKeypointBase + 2 * i, face.has_keypoints ? cv::Point2d(face.keypoints[static_cast<std::size_t>(i)]) : c);
  put(kBoxBase, cv::Point2d(face.box.x + 0.5 * face.box.width, face.box.y + 0.5 * face.box.height));
  f.x(kBoxBase + 2) = 0.5 * (face.box.width + face.box.height) / spread;
  // The two PnP poses (zero when a solve failed).
  const auto put_pose = [&](int at, const HeadPose& pose) {
    if (pose.quality == PoseQuality::kNone) {
      f.x.segment<3>(at).setZero();
      return;
    }
    const SightAngles a = sight_angles_of(pose);
    f.x(at) = a.yaw_rad;
    f.x(at + 1) = a.pitch_rad;
    f.x(at + 2) = angle_diff(a.roll_rad, f.eye_roll_rad);
  };
  put_pose(kPoseBase, fit);
  put_pose(kPoseBase + 3, keypoint_pose);
  if (!f.x.allFinite()) return std::nullopt;
  return f;
}

PoseFeatureVector mirror_features(const PoseFeatureVector& x) {
  PoseFeatureVector m;
  for (int i = 0; i < 68; ++i) {
    const int j = mirrored_landmark(i);
    m(kLandmarkBase + 2 * i) = -x(kLandmarkBase + 2 * j);
    m(kLandmarkBase + 2 * i + 1) = x(kLandmarkBase + 2 * j + 1);
  }
  for (int i = 0; i < static_cast<int>(kBlazeKeypoints); ++i) {
    const int j = kKeypointMirror[static_cast<std::size_t>(i)];
    m(kKeypointBase + 2 * i) = -x(kKeypointBase + 2 * j);
    m(kKeypointBase + 2 * i + 1) = x(kKeypointBase + 2 * j + 1);
  }
  m(kBoxBase) = -x(kBoxBase);
  m(kBoxBase + 1) = x(kBoxBase + 1);
  m(kBoxBase + 2) = x(kBoxBase + 2);
  for (const int at : {kPoseBase, kPoseBase + 3}) {  // yaw and roll change sign, pitch not
    m(at) = -x(at);
    m(at + 1) = x(at + 1);
    m(at + 2) = -x(at + 2);
  }
  return m;
}

// ---- the network ---------------------------------------------------------------------------

Eigen::Vector3d PoseRegressor::raw(const PoseFeatureVector& x) const {
  Eigen::VectorXd a = (x - input_mean).cwiseQuotient(input_scale);
  for (std::size_t l = 0; l < layers.size(); ++l) {
    Eigen::VectorXd z = layers[l].w * a + layers[l].b;
    if (l + 1 < layers.size()) z = z.array().tanh().matrix();
    a = std::move(z);
  }
  return a.head<3>().cwiseProduct(output_scale);
}

SightAngles PoseRegressor::predict(const PoseFeatures& f) const {
  const Eigen::Vector3d a = raw(f.x);
  const Eigen::Vector3d b = raw(mirror_features(f.x));
  // The mirror image's answer, mirrored back: yaw and roll change sign.
  const Eigen::Vector3d m = 0.5 * (a + Eigen::Vector3d(-b.x(), b.y(), -b.z()));
  return SightAngles{m.x(), m.y(), m.z() + f.eye_roll_rad};
}

std::string PoseRegressor::save() const {
  std::ostringstream o;
  o << kMagic << "\n";
  o << "provenance " << provenance << "\n";
  o << "features " << input_mean.size() << "\n";
  o << "layers " << layers.size() << "\n";
  const auto row = [&o](const auto& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) o << (i ? " " : "") << fmt::format("{:.9g}", v(i));
    o << "\n";
  };
  row(input_mean);
  row(input_scale);
  for (const Layer& l : layers) {
    o << "layer " << l.w.rows() << " " << l.w.cols() << "\n";
    for (Eigen::Index r = 0; r < l.w.rows(); ++r) row(l.w.row(r));
    row(l.b);
  }
  row(output_scale);
  o << "end\n";
  return o.str();
}

PoseRegressor PoseRegressor::parse(const std::string& text, const std::string& origin) {
  std::istringstream in(text);
  std::string line;
  const auto fail = [&](const std::string& what) {
    return std::runtime_error(fmt::format("pose model {}: {}", origin, what));
  };
  if (!std::getline(in, line) || line != kMagic)
    throw fail(fmt::format("not a model (first line is not '{}')", kMagic));
  PoseRegressor r;
  std::string key;
  if (!(in >> key) || key != "provenance") throw fail("no provenance line");
  std::getline(in, r.provenance);
  if (!r.provenance.empty() && r.provenance.front() == ' ') r.provenance.erase(0, 1);
  long features = 0, n_layers = 0;
  if (!(in >> key >> features) || key != "features" || features != kPoseFeatures)
    throw fail(fmt::format("expected 'features {}'", kPoseFeatures));
  if (!(in >> key >> n_layers) || key != "layers" || n_layers < 1 || n_layers > 8)
    throw fail("expected 'layers N' with N in 1..8");
  const auto read = [&](Eigen::Index n) {
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i)
      if (!(in >> v(i)) || !std::isfinite(v(i))) throw fail("a number is missing or not finite");
    return v;
  };
  r.input_mean = read(features);
  r.input_scale = read(features);
  if ((r.input_scale.array() <= 0.0).any()) throw fail("an input scale is not positive");
  long in_size = features;
  for (long l = 0; l < n_layers; ++l) {
    long rows = 0, cols = 0;
    if (!(in >> key >> rows >> cols) || key != "layer" || cols != in_size || rows < 1 || rows > 4096)
      throw fail(fmt::format("layer {}: expected 'layer OUT {}'", l + 1, in_size));
    Layer layer;
    layer.w.resize(rows, cols);
    for (long i = 0; i < rows; ++i) layer.w.row(i) = read(cols).transpose();
    layer.b = read(rows);
    r.layers.push_back(std::move(layer));
    in_size = rows;
  }
  if (in_size != 3) throw fail("the last layer must have 3 outputs (yaw, pitch, roll)");
  r.output_scale = read(3);
  if (!(in >> key) || key != "end") throw fail("no 'end' line");
  return r;
}

PoseRegressor PoseRegressor::load(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(fmt::format("pose model {}: cannot read the file", path));
  std::stringstream s;
  s << f.rdbuf();
  return parse(s.str(), path);
}

const PoseRegressor& PoseRegressor::builtin() {
  static const PoseRegressor model = parse(
#include "pose_model.inc"
      , "built in (src/vision/pose_model.inc)");
  return model;
}

}  // namespace eyecontact::vision
