#include "eyecontact/sim/pose_training.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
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

namespace {

// Where the camera model puts a head-frame point of a head at this pose.
cv::Point2d image_of(const vision::HeadPose& pose, const Eigen::Vector3d& head_m,
                     const vision::CameraIntrinsics& k) {
  const Eigen::Vector3d p = pose.position_m + pose.rotation * head_m;  // camera body
  return {k.cx_px - k.fx_px * p.y() / p.x(), k.cy_px - k.fy_px * p.z() / p.x()};
}

}  // namespace

std::vector<vision::PoseSample> render_pose_samples(
    const std::vector<FaceTexture>& textures, const std::vector<vision::FaceAnalyzer*>& analyzers,
    const vision::CameraIntrinsics& k, const PoseTrainingOptions& o, PoseTrainingStats* stats) {
  if (textures.empty() || analyzers.empty()) return {};
  const auto n = static_cast<std::size_t>(std::max(0, o.frames));
  std::vector<std::optional<vision::PoseSample>> out(n);
  std::atomic<std::size_t> next{0};
  std::atomic<int> missed{0}, elsewhere{0};
  // The nose tip, in the head frame: a face found on the head has it inside its box (grown by
  // half).
  Eigen::Vector3d nose = Eigen::Vector3d::Zero();
  for (const vision::ModelPoint& p : vision::dlib68_model_points())
    if (p.index == 30) nose = p.head_m;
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
      const double az = deg_to_rad(-8.0 + 16.0 * rng.uniform());
      const double el = deg_to_rad(-5.0 + 10.0 * rng.uniform());
      const Eigen::Vector3d p = dist * Eigen::Vector3d(std::cos(el) * std::cos(az),
                                                       std::cos(el) * std::sin(az), std::sin(el));
      const vision::HeadPose truth = vision::pose_from_camera_angles(p, yaw, pitch, roll);
      renderer.render(textures[tex], truth.rotation, truth.position_m,
                      RenderLook::random(frame_seed), frame);
      const std::vector<vision::FaceResult> faces = analyzer->analyze(frame, k);
      const cv::Point2d tip = image_of(truth, nose, k);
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
      vision::PoseSample s;
      s.x = f->x;
      s.y = Eigen::Vector3d(a.yaw_rad, a.pitch_rad, angle_diff(a.roll_rad, f->eye_roll_rad));
      out[i] = s;
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t w = 1; w < analyzers.size(); ++w) threads.emplace_back(work, analyzers[w]);
  work(analyzers.front());
  for (auto& t : threads) t.join();
  std::vector<vision::PoseSample> samples;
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

}  // namespace eyecontact::sim
