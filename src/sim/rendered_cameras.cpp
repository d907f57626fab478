#include "eyecontact/sim/rendered_cameras.hpp"

#include <filesystem>
#include <stdexcept>

#include "eyecontact/media/media.hpp"
#include "eyecontact/sim/head_benchmark.hpp"
#include "eyecontact/sim/random.hpp"

namespace eyecontact::sim {

namespace {
constexpr int kForeheadWidth = 640, kForeheadHeight = 480;  // a webcam: a face 1.2 m away is ≈ 70 px

FaceTexture participant_texture(vision::FaceAnalyzer& analyzer, std::uint64_t seed) {
  std::string why;
  const media::Plugin* media = media::plugin(&why);
  if (media == nullptr)
    throw std::runtime_error("sim.camera rendered needs the media plugin to read a portrait: " + why);
  const auto& all = packaged_portraits();
  // The participant's face: one of the packaged portraits, by seed (the first that loads from
  // there on).
  for (std::size_t i = 0; i < all.size(); ++i) {
    const auto& [name, path] = all[(seed + i) % all.size()];
    if (!std::filesystem::exists(path)) continue;
    const cv::Mat img = media->read_image(path);
    if (img.empty()) continue;
    if (auto t = texture_from_photo(analyzer, name, img)) return std::move(*t);
  }
  throw std::runtime_error(
      "sim.camera rendered: no packaged portrait to texture the participant's head with "
      "(tools/install-deps installs python-matplotlib-data, python3-skimage, opencv-doc)");
}
}  // namespace

Eigen::Vector3d eyes_in_head_frame_m() {
  // The mean of the four eye corners (landmarks 36, 39, 42, 45) of the canonical mesh.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const int l : {36, 39, 42, 45}) sum += FaceMesh::vertex_head_m(FaceMesh::landmark_vertex(l));
  return sum / 4.0;
}

RenderedCameras::RenderedCameras(const Config& config, std::uint64_t seed)
    : person_camera_pose_(vision::camera_pose_in_room(config)),
      person_k_(vision::camera_intrinsics(config.vision.camera, config.vision.camera.width_px,
                                          config.vision.camera.height_px)),
      forehead_k_(vision::CameraIntrinsics::from_hfov(kForeheadWidth, kForeheadHeight,
                                                      config.vision.fdm.hfov_rad)),
      person_renderer_(config.vision.camera.width_px, config.vision.camera.height_px, person_k_),
      forehead_renderer_(kForeheadWidth, kForeheadHeight, forehead_k_),
      person_look_(RenderLook::random(seed)),
      forehead_look_(RenderLook::random(~seed)),
      seed_(seed) {
  tracker_ = std::make_unique<vision::HeadTracker>(vision::HeadTrackerOptions::from_config(config));
  fdm_ = std::make_unique<vision::FaceAnalyzer>(vision::AnalyzerOptions::fdm(config.vision));
  texture_ = participant_texture(tracker_->analyzer(), seed);
}

RenderedCameras::~RenderedCameras() = default;

namespace {
// The participant's head in a camera's body frame: rotation and the mesh origin's position.
void head_in_camera(const ParticipantState& truth, const Pose3& camera, Eigen::Matrix3d& r,
                    Eigen::Vector3d& t) {
  const Pose3 head = Pose3::from_ypr(truth.head_position(), truth.head_yaw_rad,
                                     truth.head_pitch_rad, 0.0);
  const Eigen::Matrix3d r_room = head.transform.linear();
  const Eigen::Vector3d origin_room = truth.head_position() - r_room * eyes_in_head_frame_m();
  const Eigen::Isometry3d room_to_cam = camera.transform.inverse();
  r = room_to_cam.linear() * r_room;
  t = room_to_cam * origin_room;
}
}  // namespace

HeadObservation RenderedCameras::person_camera(const ParticipantState& truth, Nanos stamp) {
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  head_in_camera(truth, person_camera_pose_, r, t);
  person_look_.noise_seed = splitmix64(seed_ + 2 * frames_++);
  person_renderer_.render(texture_, r, t, person_look_, person_frame_);
  return tracker_->update(person_frame_, stamp, person_k_).observation;
}

bool RenderedCameras::forehead_camera(const ParticipantState& truth, const Pose3& camera) {
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  head_in_camera(truth, camera, r, t);
  if (t.x() <= 0.05) return false;  // behind the camera
  forehead_look_.noise_seed = splitmix64(seed_ + 2 * frames_ + 1);
  forehead_renderer_.render(texture_, r, t, forehead_look_, forehead_frame_);
  for (const vision::FaceResult& f : fdm_->analyze(forehead_frame_, forehead_k_)) {
    if (f.frontal) return true;
  }
  return false;
}

}  // namespace eyecontact::sim
