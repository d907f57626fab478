#include "eyecontact/vision/pose_regressor.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/vision/head_pose.hpp"
#include "eyecontact/vision/landmarks.hpp"

namespace eyecontact::vision {

namespace {

constexpr int kLandmarkBase = 0;
constexpr int kKeypointBase = 2 * 68;
constexpr int kBoxBase = kKeypointBase + 2 * static_cast<int>(kBlazeKeypoints);
constexpr int kPoseBase = kBoxBase + 3;
constexpr std::array<int, kBlazeKeypoints> kKeypointMirror{1, 0, 2, 3, 5, 4};
constexpr const char* kMagic = "eyecontact-pose-mlp 1";

Eigen::Matrix3d turn_z(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }
Eigen::Matrix3d turn_y(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); }
Eigen::Matrix3d turn_x(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }

// The line of sight from the head to the camera, as a frame (x along it, z as up as it gets).
Eigen::Matrix3d sight_frame(const Eigen::Vector3d& position_m) {
  const Eigen::Vector3d d = -position_m;
  return turn_z(direction_yaw_rad(d)) * turn_y(-direction_pitch_rad(d));
}

cv::Point2d mean_of(const std::array<cv::Point2f, 68>& l, int from, int to) {
  cv::Point2d c(0, 0);
  for (int i = from; i <= to; ++i) c += cv::Point2d(l[static_cast<std::size_t>(i)]);
  return c * (1.0 / (to - from + 1));
}

}  // namespace

SightAngles sight_angles_of(const HeadPose& pose) {
  const Eigen::Vector3d s = ypr_of(sight_frame(pose.position_m).transpose() * pose.rotation);
  return SightAngles{s.x(), s.y(), s.z()};
}

HeadPose pose_from_sight_angles(const Eigen::Vector3d& position_m, const SightAngles& a,
                                PoseQuality quality) {
  HeadPose p;
  p.rotation = sight_frame(position_m) * turn_z(a.yaw_rad) * turn_y(-a.pitch_rad) * turn_x(a.roll_rad);
  p.position_m = position_m;
  p.quality = quality;
  update_angles(p);
  return p;
}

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
  const auto fail = [&](const std::string& what) -> PoseRegressor {
    throw std::runtime_error(fmt::format("pose model {}: {}", origin, what));
  };
  if (!std::getline(in, line) || line != kMagic) return fail(fmt::format("not a model (first line is not '{}')", kMagic));
  PoseRegressor r;
  std::string key;
  if (!(in >> key) || key != "provenance") return fail("no provenance line");
  std::getline(in, r.provenance);
  if (!r.provenance.empty() && r.provenance.front() == ' ') r.provenance.erase(0, 1);
  long features = 0, n_layers = 0;
  if (!(in >> key >> features) || key != "features" || features != kPoseFeatures)
    return fail(fmt::format("expected 'features {}'", kPoseFeatures));
  if (!(in >> key >> n_layers) || key != "layers" || n_layers < 1 || n_layers > 8)
    return fail("expected 'layers N' with N in 1..8");
  const auto read = [&](Eigen::Index n) {
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i)
      if (!(in >> v(i)) || !std::isfinite(v(i))) fail("a number is missing or not finite");
    return v;
  };
  r.input_mean = read(features);
  r.input_scale = read(features);
  if ((r.input_scale.array() <= 0.0).any()) return fail("an input scale is not positive");
  long in_size = features;
  for (long l = 0; l < n_layers; ++l) {
    long rows = 0, cols = 0;
    if (!(in >> key >> rows >> cols) || key != "layer" || cols != in_size || rows < 1 || rows > 4096)
      return fail(fmt::format("layer {}: expected 'layer OUT {}'", l + 1, in_size));
    Layer layer;
    layer.w.resize(rows, cols);
    for (long i = 0; i < rows; ++i) layer.w.row(i) = read(cols).transpose();
    layer.b = read(rows);
    r.layers.push_back(std::move(layer));
    in_size = rows;
  }
  if (in_size != 3) return fail("the last layer must have 3 outputs (yaw, pitch, roll)");
  r.output_scale = read(3);
  if (!(in >> key) || key != "end") return fail("no 'end' line");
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

// ---- training --------------------------------------------------------------------------------

PoseRegressor train_pose_regressor(const std::vector<PoseSample>& samples,
                                   const PoseTrainOptions& options, PoseTrainReport* report) {
  if (samples.empty()) throw std::invalid_argument("train_pose_regressor: no samples");
  // The samples and their mirror images.
  const Eigen::Index n = static_cast<Eigen::Index>(2 * samples.size());
  Eigen::MatrixXd x(kPoseFeatures, n), y(3, n);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(2 * i);
    x.col(k) = samples[i].x;
    y.col(k) = samples[i].y;
    x.col(k + 1) = mirror_features(samples[i].x);
    y.col(k + 1) = Eigen::Vector3d(-samples[i].y.x(), samples[i].y.y(), -samples[i].y.z());
  }
  PoseRegressor r;
  r.input_mean = x.rowwise().mean();
  r.input_scale = ((x.colwise() - r.input_mean).array().square().rowwise().mean().sqrt() + 1e-6).matrix();
  r.output_scale = (y.array().square().rowwise().mean().sqrt() + 1e-6).matrix();
  const Eigen::MatrixXd xs = (x.colwise() - r.input_mean).array().colwise() / r.input_scale.array();
  const Eigen::MatrixXd ys = y.array().colwise() / r.output_scale.array();

  std::mt19937_64 rng(options.seed);
  const auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const auto gauss = [&uniform] {  // Box–Muller, one value a call
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  };
  std::vector<int> sizes{kPoseFeatures};
  for (int h : options.hidden) sizes.push_back(h);
  sizes.push_back(3);
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    PoseRegressor::Layer layer;
    const double limit = std::sqrt(6.0 / (sizes[l] + sizes[l + 1]));
    layer.w.resize(sizes[l + 1], sizes[l]);
    for (Eigen::Index i = 0; i < layer.w.size(); ++i) layer.w.data()[i] = limit * (2.0 * uniform() - 1.0);
    layer.b = Eigen::VectorXd::Zero(sizes[l + 1]);
    r.layers.push_back(std::move(layer));
  }
  const std::size_t nl = r.layers.size();
  // Features the network may not use: their first-layer weights are zero and stay so.
  const Eigen::Index first_used = options.use_points ? 0 : kPoseBase;  // not the points, not the box
  r.layers.front().w.leftCols(first_used).setZero();
  // Adam.
  std::vector<Eigen::MatrixXd> mw(nl), vw(nl);
  std::vector<Eigen::VectorXd> mb(nl), vb(nl);
  for (std::size_t l = 0; l < nl; ++l) {
    mw[l] = vw[l] = Eigen::MatrixXd::Zero(r.layers[l].w.rows(), r.layers[l].w.cols());
    mb[l] = vb[l] = Eigen::VectorXd::Zero(r.layers[l].b.size());
  }
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999, kEps = 1e-8;
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::vector<Eigen::MatrixXd> act(nl + 1);
  long step = 0;
  const long steps_total =
      static_cast<long>(options.epochs) * ((n + options.batch - 1) / options.batch);
  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    for (Eigen::Index i = n - 1; i > 0; --i)
      std::swap(order[static_cast<std::size_t>(i)],
                order[static_cast<std::size_t>(rng() % static_cast<std::uint64_t>(i + 1))]);
    for (Eigen::Index start = 0; start < n; start += options.batch) {
      const Eigen::Index b = std::min<Eigen::Index>(options.batch, n - start);
      act[0].resize(kPoseFeatures, b);
      Eigen::MatrixXd target(3, b);
      for (Eigen::Index j = 0; j < b; ++j) {
        const Eigen::Index c = order[static_cast<std::size_t>(start + j)];
        for (Eigen::Index i = 0; i < kPoseFeatures; ++i) {
          const double sd = i < kBoxBase    ? options.point_noise
                            : i < kPoseBase     ? 0.0
                            : i < kPoseBase + 3 ? options.angle_noise
                                                : options.keypoint_angle_noise;
          act[0](i, j) = sd > 0.0 ? xs(i, c) + sd * gauss() / r.input_scale(i) : xs(i, c);
        }
        target.col(j) = ys.col(c);
      }
      for (std::size_t l = 0; l < nl; ++l) {
        act[l + 1] = (r.layers[l].w * act[l]).colwise() + r.layers[l].b;
        if (l + 1 < nl) act[l + 1] = act[l + 1].array().tanh();
      }
      Eigen::MatrixXd delta = (act[nl] - target) * (2.0 / static_cast<double>(b));
      // Cosine decay of the learning rate to a tenth.
      const double progress = static_cast<double>(step) / static_cast<double>(std::max(1L, steps_total));
      const double lr = options.learning_rate * (0.1 + 0.9 * 0.5 * (1.0 + std::cos(kPi * progress)));
      ++step;
      const double c1 = 1.0 - std::pow(kBeta1, static_cast<double>(step));
      const double c2 = 1.0 - std::pow(kBeta2, static_cast<double>(step));
      for (std::size_t l = nl; l-- > 0;) {
        const Eigen::MatrixXd gw = delta * act[l].transpose() + options.weight_decay * r.layers[l].w;
        const Eigen::VectorXd gb = delta.rowwise().sum();
        if (l > 0)
          delta = (r.layers[l].w.transpose() * delta).cwiseProduct(
              (1.0 - act[l].array().square()).matrix());
        mw[l] = kBeta1 * mw[l] + (1.0 - kBeta1) * gw;
        vw[l] = kBeta2 * vw[l] + (1.0 - kBeta2) * gw.cwiseProduct(gw);
        mb[l] = kBeta1 * mb[l] + (1.0 - kBeta1) * gb;
        vb[l] = kBeta2 * vb[l] + (1.0 - kBeta2) * gb.cwiseProduct(gb);
        r.layers[l].w.array() -= lr * (mw[l].array() / c1) / ((vw[l].array() / c2).sqrt() + kEps);
        r.layers[l].b.array() -= lr * (mb[l].array() / c1) / ((vb[l].array() / c2).sqrt() + kEps);
      }
      r.layers.front().w.leftCols(first_used).setZero();
    }
  }
  if (report) {
    double sq = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double e = r.raw(x.col(j)).x() - y(0, j);
      sq += e * e;
    }
    report->train_rmse_deg = rad_to_deg(std::sqrt(sq / static_cast<double>(n)));
    report->samples = static_cast<int>(samples.size());
  }
  return r;
}

}  // namespace eyecontact::vision
