#include "eyecontact/sim/pose_training.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <optional>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/sim/head_benchmark.hpp"
#include "eyecontact/sim/random.hpp"
#include "eyecontact/vision/head_pose.hpp"

namespace eyecontact::sim {

const std::vector<std::pair<std::string, std::string>>& training_photos() {
  static const std::string dlib = "/usr/share/doc/libdlib19.1/examples/faces/";  // libdlib19.1
  static const std::string html = "/usr/share/doc/opencv-doc/opencv4/html/";     // opencv-doc
  static const std::vector<std::pair<std::string, std::string>> p = {
      {"voc_2007_007763", dlib + "2007_007763.jpg"}, {"voc_2008_001009", dlib + "2008_001009.jpg"},
      {"voc_2008_001322", dlib + "2008_001322.jpg"}, {"voc_2008_002079", dlib + "2008_002079.jpg"},
      {"voc_2008_002470", dlib + "2008_002470.jpg"}, {"voc_2008_002506", dlib + "2008_002506.jpg"},
      {"voc_2008_004176", dlib + "2008_004176.jpg"}, {"voc_2008_007676", dlib + "2008_007676.jpg"},
      {"voc_2009_004587", dlib + "2009_004587.jpg"}, {"bald_guys", dlib + "bald_guys.jpg"},
      {"tom_cruise", dlib + "Tom_Cruise_avp_2014_4.jpg"},
      {"helen_230501201", html + "230501201_1.jpg"},  // the fourth packaged portrait
      {"face_swapped", html + "face_swapped.jpg"},   {"face_detection", html + "faceDetection.png"},
      {"facereg", html + "facereg.jpg"},             {"example", html + "example.jpg"},
      {"lbp_yale", html + "lbp_yale.jpg"},
  };
  return p;
}

std::vector<FaceTexture> textures_from_photo(vision::FaceAnalyzer& analyzer, const std::string& name,
                                             const cv::Mat& image, int min_face_px) {
  cv::Mat bgr = image;
  if (image.channels() == 1) cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  if (bgr.empty() || bgr.type() != CV_8UC3) return {};
  const vision::CameraIntrinsics k =
      vision::CameraIntrinsics::from_hfov(bgr.cols, bgr.rows, deg_to_rad(60.0));
  std::vector<FaceTexture> out;
  const double near = deg_to_rad(25.0);
  for (const vision::FaceResult& f : analyzer.analyze(bgr, k)) {
    if (!f.has_landmarks || f.fit_pose.quality == vision::PoseQuality::kNone) continue;
    if (f.detection.box.width < static_cast<float>(min_face_px)) continue;
    if (std::abs(f.fit_pose.yaw_rad) > near || std::abs(f.fit_pose.pitch_rad) > near) continue;
    out.push_back(FaceTexture::from_portrait(name + "_" + std::to_string(out.size() + 1), bgr,
                                             f.landmarks));
  }
  return out;
}

std::vector<PoseSample> render_pose_samples(
    const std::vector<FaceTexture>& textures, const std::vector<vision::FaceAnalyzer*>& analyzers,
    const vision::CameraIntrinsics& k, const PoseTrainingOptions& o, PoseTrainingStats* stats) {
  if (textures.empty() || analyzers.empty()) return {};
  const auto n = static_cast<std::size_t>(std::max(0, o.frames));
  std::vector<std::optional<PoseSample>> out(n);
  std::atomic<std::size_t> next{0};
  std::atomic<int> missed{0}, elsewhere{0};
  // A face found on the head has the nose tip (landmark 30) inside its box, grown by half.
  const int nose = FaceMesh::landmark_vertex(30);
  const auto work = [&](vision::FaceAnalyzer* analyzer) {
    HeadRenderer renderer(o.width_px, o.height_px, k);
    cv::Mat frame;
    for (std::size_t i = next++; i < n; i = next++) {
      Random rng(splitmix64(o.seed * 0x9E3779B97F4A7C15ull + i));
      const double yaw = deg_to_rad(o.max_yaw_deg * (2.0 * rng.uniform() - 1.0));
      const double pitch = deg_to_rad(o.max_pitch_deg * (2.0 * rng.uniform() - 1.0));
      const double roll = deg_to_rad(o.max_roll_deg * (2.0 * rng.uniform() - 1.0));
      const double dist = o.min_distance_m + (o.max_distance_m - o.min_distance_m) * rng.uniform();
      const std::size_t tex = rng.index(textures.size());
      const std::uint64_t frame_seed = splitmix64(o.seed ^ (0xA5A5ull + i * 7919ull));
      const vision::HeadPose truth =
          vision::pose_from_camera_angles(head_position_near_axis(rng, dist), yaw, pitch, roll);
      renderer.render(textures[tex], truth.rotation, truth.position_m,
                      RenderLook::random(frame_seed), frame);
      const std::vector<vision::FaceResult> faces = analyzer->analyze(frame, k);
      const cv::Point2d tip = renderer.project(nose, truth.rotation, truth.position_m);
      const vision::FaceResult* on_head = nullptr;
      for (const vision::FaceResult& f : faces) {
        const cv::Rect2f& b = f.detection.box;
        const cv::Rect2d grown(b.x - 0.25 * b.width, b.y - 0.25 * b.height, 1.5 * b.width,
                               1.5 * b.height);
        if (grown.contains(tip)) {
          on_head = &f;
          break;
        }
      }
      if (faces.empty()) ++missed;
      else if (on_head == nullptr) ++elsewhere;
      if (on_head == nullptr || !on_head->has_landmarks || !on_head->detection.has_keypoints)
        continue;
      const std::optional<vision::PoseFeatures> f = vision::pose_features(
          on_head->detection, on_head->landmarks, on_head->fit_pose, on_head->keypoint_pose);
      if (!f) continue;
      const vision::SightAngles a = vision::sight_angles_of(truth);
      PoseSample s;
      s.x = f->x;
      s.y = Eigen::Vector3d(a.yaw_rad, a.pitch_rad, angle_diff(a.roll_rad, f->eye_roll_rad));
      out[i] = s;
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t w = 1; w < analyzers.size(); ++w) threads.emplace_back(work, analyzers[w]);
  work(analyzers.front());
  for (auto& t : threads) t.join();
  std::vector<PoseSample> samples;
  for (auto& s : out)
    if (s) samples.push_back(*s);
  if (stats) {
    stats->frames = static_cast<int>(n);
    stats->samples = static_cast<int>(samples.size());
    stats->missed = missed;
    stats->elsewhere = elsewhere;
  }
  return samples;
}

// ---- training --------------------------------------------------------------------------------

vision::PoseRegressor train_pose_regressor(const std::vector<PoseSample>& samples,
                                   const PoseTrainOptions& options, PoseTrainReport* report) {
  if (samples.empty()) throw std::invalid_argument("train_pose_regressor: no samples");
  // The samples and their mirror images.
  const Eigen::Index n = static_cast<Eigen::Index>(2 * samples.size());
  Eigen::MatrixXd x(vision::kPoseFeatures, n), y(3, n);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(2 * i);
    x.col(k) = samples[i].x;
    y.col(k) = samples[i].y;
    x.col(k + 1) = vision::mirror_features(samples[i].x);
    y.col(k + 1) = Eigen::Vector3d(-samples[i].y.x(), samples[i].y.y(), -samples[i].y.z());
  }
  vision::PoseRegressor r;
  r.input_mean = x.rowwise().mean();
  r.input_scale = ((x.colwise() - r.input_mean).array().square().rowwise().mean().sqrt() + 1e-6).matrix();
  r.output_scale = (y.array().square().rowwise().mean().sqrt() + 1e-6).matrix();
  const Eigen::MatrixXd xs = (x.colwise() - r.input_mean).array().colwise() / r.input_scale.array();
  const Eigen::MatrixXd ys = y.array().colwise() / r.output_scale.array();

  Random rng(options.seed);
  std::vector<int> sizes{vision::kPoseFeatures};
  for (int h : options.hidden) sizes.push_back(h);
  sizes.push_back(3);
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    vision::PoseRegressor::Layer layer;
    const double limit = std::sqrt(6.0 / (sizes[l] + sizes[l + 1]));
    layer.w.resize(sizes[l + 1], sizes[l]);
    for (Eigen::Index i = 0; i < layer.w.size(); ++i) layer.w.data()[i] = limit * (2.0 * rng.uniform() - 1.0);
    layer.b = Eigen::VectorXd::Zero(sizes[l + 1]);
    r.layers.push_back(std::move(layer));
  }
  const std::size_t nl = r.layers.size();
  // Features the network may not use: their first-layer weights are zero and stay so.
  const Eigen::Index first_used = options.use_points ? 0 : vision::kPoseFeatureFitPose;  // not the points, not the box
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
                order[static_cast<std::size_t>(rng.bits() % static_cast<std::uint64_t>(i + 1))]);
    for (Eigen::Index start = 0; start < n; start += options.batch) {
      const Eigen::Index b = std::min<Eigen::Index>(options.batch, n - start);
      act[0].resize(vision::kPoseFeatures, b);
      Eigen::MatrixXd target(3, b);
      for (Eigen::Index j = 0; j < b; ++j) {
        const Eigen::Index c = order[static_cast<std::size_t>(start + j)];
        for (Eigen::Index i = 0; i < vision::kPoseFeatures; ++i) {
          const double sd = i < vision::kPoseFeatureBox            ? options.point_noise
                            : i < vision::kPoseFeatureFitPose      ? 0.0
                            : i < vision::kPoseFeatureKeypointPose ? options.angle_noise
                                                                   : options.keypoint_angle_noise;
          act[0](i, j) = sd > 0.0 ? xs(i, c) + sd * rng.normal() / r.input_scale(i) : xs(i, c);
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

}  // namespace eyecontact::sim
