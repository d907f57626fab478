// `eyecontact head-truth RECORDING [--config FILE] [--marker-id N] [--marker-length-m L]
//  [--dictionary D] [--calibration-frames N] [--csv FILE]`: the head tracker's accuracy against
// recorded ground truth. RECORDING (a video or an image sequence from the person-facing camera,
// calibrated intrinsics in vision.camera) shows a subject wearing an ArUco marker on a headband;
// during the first N frames the subject looks straight into the camera (that calibrates the
// marker's mounting offset), then sweeps yaw, pitch and roll. Prints the mean absolute error per
// |true yaw| bin (0–30°, 30–60°, 60–90°) and how often the tracker had no pose; --csv writes one
// line per frame. docs/vision.md describes the recording protocol.
// Exit 0 ok, 1 the recording cannot be read or has no marker, 2 bad flags, 78 config error,
// 79 a model is missing.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <opencv2/aruco.hpp>

#include "eyecontact/core/exit_code.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/embedded_configs.hpp"
#include "eyecontact/media/media.hpp"
#include "eyecontact/vision/head_tracker.hpp"
#include "eyecontact/vision/head_truth.hpp"
#include "registry.hpp"
#include "tool_config.hpp"

namespace {

using namespace eyecontact;
using namespace eyecontact::vision;

struct TruthOptions {
  std::string recording;
  std::string config;
  int marker_id = 0;
  double marker_length_m = 0.08;
  std::string dictionary = "4x4_50";
  int calibration_frames = 30;
  std::string csv;
};

int run_head_truth(const TruthOptions& o) {
  const std::string me = "eyecontact head-truth";
  const std::pair<std::string_view, int> dictionaries[] = {
      {"4x4_50", cv::aruco::DICT_4X4_50},   {"4x4_100", cv::aruco::DICT_4X4_100},
      {"5x5_100", cv::aruco::DICT_5X5_100}, {"6x6_250", cv::aruco::DICT_6X6_250},
      {"aruco_original", cv::aruco::DICT_ARUCO_ORIGINAL}};
  int dict = -1;
  for (const auto& [name, id] : dictionaries)
    if (name == o.dictionary) dict = id;
  if (dict < 0) {
    std::cerr << me << ": --dictionary: allowed 4x4_50, 4x4_100, 5x5_100, 6x6_250, aruco_original\n";
    return eyecontact::kExitUsage;
  }
  const std::optional<Config> loaded = apps::load_tool_config(o.config);
  if (!loaded) return eyecontact::kExitConfig;
  const Config& config = *loaded;
  std::unique_ptr<HeadTracker> tracker;
  try {
    tracker = std::make_unique<HeadTracker>(HeadTrackerOptions::from_config(config));
  } catch (const ModelError& e) {
    std::cerr << me << ": " << e.what() << "\n";
    return eyecontact::kExitModel;
  }
  std::string why;
  const media::Plugin* media = media::plugin(&why);
  if (media == nullptr) {
    std::cerr << me << ": cannot read videos without the media plugin: " << why << "\n";
    return eyecontact::kExitFailure;
  }
  const auto cap = media->new_reader();
  if (!cap->open_file(o.recording, o.recording.find('%') != std::string::npos)) {
    std::cerr << me << ": cannot open '" << o.recording << "'\n";
    return eyecontact::kExitFailure;
  }
  double fps = cap->fps();
  if (!(fps > 0.0 && fps < 1000.0)) fps = config.vision.camera.fps;
  std::ofstream csv;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    if (!csv) {
      std::cerr << me << ": cannot write '" << o.csv << "'\n";
      return eyecontact::kExitFailure;
    }
    csv << "frame,t_s,marker,calibrating,true_yaw_deg,true_pitch_deg,true_roll_deg,visible,"
           "quality,yaw_deg,pitch_deg,roll_deg\n";
  }
  ArucoMarkerTracker marker(ArucoOptions{dict, o.marker_id, o.marker_length_m});
  HeadTruthEvaluator eval(o.calibration_frames);
  cv::Mat frame;
  int n = 0;
  for (; cap->grab() && cap->retrieve(frame); ++n) {
    const CameraIntrinsics k = camera_intrinsics(config.vision.camera, frame.cols, frame.rows);
    const HeadFrame hf = tracker->update(frame, from_seconds(n / fps), k);
    const MarkerPose m = marker.detect(frame, k);
    const TruthSample s = eval.add(m, hf.pose);
    if (csv) {
      csv << fmt::format("{},{:.3f},{},{},", n, n / fps, m.found ? 1 : 0, s.calibrating ? 1 : 0);
      if (m.found && !s.calibrating)
        csv << fmt::format("{:.2f},{:.2f},{:.2f},", rad_to_deg(s.truth.yaw_rad),
                           rad_to_deg(s.truth.pitch_rad), rad_to_deg(s.truth.roll_rad));
      else
        csv << ",,,";
      csv << (hf.observation.visible ? 1 : 0) << ","
          << static_cast<int>(hf.pose.quality) << ",";
      if (hf.pose.quality != PoseQuality::kNone)
        csv << fmt::format("{:.2f},{:.2f},{:.2f}", rad_to_deg(hf.pose.yaw_rad),
                           rad_to_deg(hf.pose.pitch_rad), rad_to_deg(hf.pose.roll_rad));
      else
        csv << ",,";
      csv << "\n";
    }
  }
  if (!eval.calibrated()) {
    std::cerr << me << ": " << n << " frames; marker " << o.marker_id << " was seen in fewer than "
              << o.calibration_frames << " frames, so the mounting offset is not calibrated\n";
    return eyecontact::kExitFailure;
  }
  std::cout << fmt::format("{}: {} frames, {} without the marker, {} beyond 90° yaw\n", o.recording,
                           n, eval.frames_without_marker(), eval.beyond_90());
  std::cout << "|true yaw|   frames  with pose  MAE yaw  MAE pitch  MAE roll (deg)\n";
  const char* names[] = {"0-30", "30-60", "60-90"};
  for (std::size_t i = 0; i < eval.bins().size(); ++i) {
    const TruthBin& b = eval.bins()[i];
    std::cout << fmt::format("{:>10} {:>8} {:>10} {:>8.2f} {:>10.2f} {:>9.2f}\n", names[i], b.frames,
                             b.estimated, b.mae_yaw_deg(), b.mae_pitch_deg(), b.mae_roll_deg());
  }
  return 0;
}

}  // namespace

EYECONTACT_COMMAND(add_head_truth) {
  static TruthOptions o;
  auto* cmd = root.add_subcommand(
      "head-truth", "head-pose error against an ArUco-on-headband recording (per yaw bin)");
  cmd->add_option("RECORDING", o.recording, "video or image sequence (printf pattern)")
      ->required();
  cmd->add_option("--config", o.config,
                  "YAML config: vision.camera intrinsics (calibrate the camera first)");
  cmd->add_option("--marker-id", o.marker_id, "id of the marker on the headband")
      ->capture_default_str();
  cmd->add_option("--marker-length-m", o.marker_length_m, "printed side of the marker, metres")
      ->check(CLI::Range(0.005, 1.0))
      ->capture_default_str();
  cmd->add_option("--dictionary", o.dictionary,
                  "ArUco dictionary: 4x4_50, 4x4_100, 5x5_100, 6x6_250, aruco_original")
      ->capture_default_str();
  cmd->add_option("--calibration-frames", o.calibration_frames,
                  "first frames with the marker, subject looking into the camera")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--csv", o.csv, "write one line per frame (truth and estimate) to FILE");
  cmd->callback([&ctx] { ctx.exit_code = run_head_truth(o); });
}
