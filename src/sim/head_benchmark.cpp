#include "eyecontact/sim/head_benchmark.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <thread>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/sim/random.hpp"
#include "eyecontact/vision/head_pose.hpp"

namespace eyecontact::sim {

HeadBenchmarkGrid::HeadBenchmarkGrid() {
  for (int y = -90; y <= 90; y += 5) yaw_deg.push_back(y);
}

const std::vector<std::pair<std::string, std::string>>& packaged_portraits() {
  static const std::vector<std::pair<std::string, std::string>> p = {
      {"grace_hopper", "/usr/share/matplotlib/mpl-data/sample_data/grace_hopper.jpg"},
      {"astronaut", "/usr/lib/python3/dist-packages/skimage/data/astronaut.png"},
      {"helen_227943776", "/usr/share/doc/opencv-doc/opencv4/html/227943776_1.jpg"},
      {"helen_230501201", "/usr/share/doc/opencv-doc/opencv4/html/230501201_1.jpg"},
  };
  return p;
}

HeadEstimator hdtm_estimator(vision::FaceAnalyzer& analyzer) {
  return [&analyzer](const cv::Mat& img,
                     const vision::CameraIntrinsics& k) -> std::optional<vision::HeadPose> {
    for (const vision::FaceResult& f : analyzer.analyze_still(img, k))
      if (f.pose.quality != vision::PoseQuality::kNone) return f.pose;
    return std::nullopt;
  };
}

std::optional<FaceTexture> texture_from_photo(vision::FaceAnalyzer& analyzer, std::string name,
                                              const cv::Mat& bgr) {
  const vision::CameraIntrinsics k =
      vision::CameraIntrinsics::from_hfov(bgr.cols, bgr.rows, deg_to_rad(60.0));
  const std::vector<vision::FaceResult> faces = analyzer.analyze(bgr, k);
  if (faces.empty() || !faces.front().has_landmarks) return std::nullopt;
  return FaceTexture::from_portrait(std::move(name), bgr, faces.front().landmarks);
}

Eigen::Vector3d head_position_near_axis(Random& rng, double distance_m) {
  const double az = deg_to_rad(-8.0 + 16.0 * rng.uniform());
  const double el = deg_to_rad(-5.0 + 10.0 * rng.uniform());
  return distance_m * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                      std::sin(el));
}

vision::HeadPose benchmark_pose(const HeadBenchmarkGrid& /*g*/, double yaw_deg, double pitch_deg,
                                double roll_deg, double distance_m, std::uint64_t frame_seed) {
  Random rng(splitmix64(frame_seed ^ 0x504F5345ull));
  return vision::pose_from_camera_angles(head_position_near_axis(rng, distance_m),
                                         deg_to_rad(yaw_deg), deg_to_rad(pitch_deg),
                                         deg_to_rad(roll_deg));
}

HeadBenchmark::HeadBenchmark(HeadBenchmarkGrid grid, const vision::CameraIntrinsics& k)
    : grid_(std::move(grid)), k_(k) {}

std::vector<HeadBenchmarkSample> HeadBenchmark::run(
    const std::vector<FaceTexture>& textures, const std::vector<HeadEstimator>& estimators,
    const std::function<void(std::size_t, const cv::Mat&, const HeadBenchmarkSample&)>& on_frame)
    const {
  struct Point {
    double yaw, pitch, roll, dist;
    int texture;
  };
  std::vector<Point> points;
  for (std::size_t t = 0; t < textures.size(); ++t)
    for (double d : grid_.distance_m)
      for (double r : grid_.roll_deg)
        for (double p : grid_.pitch_deg)
          for (double y : grid_.yaw_deg) points.push_back({y, p, r, d, static_cast<int>(t)});
  std::vector<HeadBenchmarkSample> out(points.size());
  std::atomic<std::size_t> next{0};
  std::mutex lock;
  const auto work = [&](const HeadEstimator& estimate) {
    HeadRenderer renderer(grid_.width_px, grid_.height_px, k_);
    cv::Mat frame;
    for (std::size_t i = next++; i < points.size(); i = next++) {
      const Point& q = points[i];
      const std::uint64_t frame_seed = splitmix64(grid_.seed * 1'000'003ull + i);
      const vision::HeadPose truth = benchmark_pose(grid_, q.yaw, q.pitch, q.roll, q.dist, frame_seed);
      renderer.render(textures[static_cast<std::size_t>(q.texture)], truth.rotation,
                      truth.position_m, RenderLook::random(frame_seed), frame);
      HeadBenchmarkSample s;
      s.yaw_deg = q.yaw, s.pitch_deg = q.pitch, s.roll_deg = q.roll, s.distance_m = q.dist;
      s.texture = q.texture;
      if (const auto pose = estimate(frame, k_)) {
        s.detected = true;
        s.quality = pose->quality;
        s.est_yaw_deg = rad_to_deg(pose->yaw_rad);
        s.est_pitch_deg = rad_to_deg(pose->pitch_rad);
        s.est_roll_deg = rad_to_deg(pose->roll_rad);
      }
      out[i] = s;
      if (on_frame) {
        const std::lock_guard g(lock);
        on_frame(i, frame, s);
      }
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t w = 1; w < estimators.size(); ++w) threads.emplace_back(work, std::cref(estimators[w]));
  if (!estimators.empty()) work(estimators.front());
  for (auto& t : threads) t.join();
  return out;
}

namespace {
// The signed error, wrapped into (−180°, 180°].
double angle_error_deg(double est, double truth) {
  return rad_to_deg(angle_diff(deg_to_rad(est), deg_to_rad(truth)));
}
bool correct_side(const HeadBenchmarkSample& s) {
  if (!s.detected) return false;
  if (std::abs(s.yaw_deg) < 2.5) return true;
  return (s.est_yaw_deg > 0.0) == (s.yaw_deg > 0.0);
}
}  // namespace

std::vector<HeadBenchmarkBin> HeadBenchmark::bins(const std::vector<HeadBenchmarkSample>& samples) {
  std::map<long, HeadBenchmarkBin> by;
  for (const HeadBenchmarkSample& s : samples) {
    const long key = std::lround(s.yaw_deg / 5.0);
    HeadBenchmarkBin& b = by[key];
    b.yaw_deg = 5.0 * static_cast<double>(key);
    ++b.n;
    if (correct_side(s)) ++b.correct_side_n;
    if (!s.detected) continue;
    ++b.detected;
    if (s.quality == vision::PoseQuality::kFine) ++b.fine;
    const double ey = angle_error_deg(s.est_yaw_deg, s.yaw_deg);
    const double ep = angle_error_deg(s.est_pitch_deg, s.pitch_deg);
    const double er = angle_error_deg(s.est_roll_deg, s.roll_deg);
    b.mae_yaw_deg += std::abs(ey), b.mae_pitch_deg += std::abs(ep), b.mae_roll_deg += std::abs(er);
    b.bias_yaw_deg += ey, b.bias_pitch_deg += ep, b.bias_roll_deg += er;
  }
  std::vector<HeadBenchmarkBin> out;
  for (auto& [key, b] : by) {
    if (b.detected > 0) {
      const double n = b.detected;
      b.mae_yaw_deg /= n, b.mae_pitch_deg /= n, b.mae_roll_deg /= n;
      b.bias_yaw_deg /= n, b.bias_pitch_deg /= n, b.bias_roll_deg /= n;
    }
    out.push_back(b);
  }
  return out;
}

HeadBenchmarkSummary HeadBenchmark::summary(const std::vector<HeadBenchmarkSample>& samples) {
  HeadBenchmarkSummary s;
  int n45 = 0, d45 = 0, n75 = 0, nb = 0, sideb = 0, w15 = 0, db = 0;
  double ey45 = 0, ep45 = 0, er45 = 0, ey75 = 0, eyb = 0;
  for (const HeadBenchmarkSample& x : samples) {
    const double ay = std::abs(x.yaw_deg);
    const double ey = std::abs(angle_error_deg(x.est_yaw_deg, x.yaw_deg));
    if (ay <= 45.0 + 1e-9) {
      ++n45;
      if (x.detected) {
        ++d45;
        ey45 += ey;
        ep45 += std::abs(angle_error_deg(x.est_pitch_deg, x.pitch_deg));
        er45 += std::abs(angle_error_deg(x.est_roll_deg, x.roll_deg));
      }
    }
    if (ay <= 75.0 + 1e-9 && x.detected) {
      ++n75;
      ey75 += ey;
    }
    if (ay > 75.0 + 1e-9) {
      ++nb;
      if (correct_side(x)) ++sideb;
      if (x.detected) {
        ++db;
        eyb += ey;
        if (ey <= 15.0) ++w15;
      }
    }
  }
  s.detected_45 = n45 ? static_cast<double>(d45) / n45 : 0.0;
  if (d45) s.mae_yaw_45 = ey45 / d45, s.mae_pitch_45 = ep45 / d45, s.mae_roll_45 = er45 / d45;
  if (n75) s.mae_yaw_75 = ey75 / n75;
  if (nb) s.correct_side_beyond_75 = static_cast<double>(sideb) / nb;
  if (nb) s.within_15_beyond_75 = static_cast<double>(w15) / nb;
  if (db) s.mae_yaw_beyond_75 = eyb / db;
  return s;
}

}  // namespace eyecontact::sim
