// `eyecontact head IMAGE_OR_VIDEO... [--config FILE] [--json] [--bench]`: runs the HDTM/FDM face
// pipeline (vision.detector, vision.landmarks, the pose solver) offline. For an image: every face
// it finds. For a video or an image sequence (printf pattern): the head tracker frame by frame
// (ROI tracking, filtering), every frame's faces plus the tracked head in the room frame.
// Intrinsics: vision.camera (fx_px … or hfov_deg) for the input's size.
// --bench: per input, the full per-frame cost (detection, landmarks, pose) while tracking (ROI
// around the face) and while searching (whole frame), single-threaded.
// Exit 0 ok, 1 an input cannot be read, 2 bad flags, 78 config error, 79 a model is missing.

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>

#include "eyecontact/core/exit_code.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/embedded_configs.hpp"
#include "eyecontact/core/geometry.hpp"
#include "eyecontact/media/media.hpp"
#include "eyecontact/vision/face_analyzer.hpp"
#include "eyecontact/vision/head_tracker.hpp"
#include "head_benchmark.hpp"
#include "registry.hpp"
#include "tool_config.hpp"

namespace {

using namespace eyecontact;
using namespace eyecontact::vision;

struct HeadOptions {
  std::vector<std::string> inputs;
  std::string config;
  bool json = false;
  bool bench = false;
  int bench_frames = 100;
};

double r2(double v) { return std::round(v * 100.0) / 100.0; }

std::string_view quality_name(PoseQuality q) {
  switch (q) {
    case PoseQuality::kFine: return "fine";
    case PoseQuality::kCoarse: return "coarse";
    case PoseQuality::kNone: return "none";
  }
  return "?";
}

nlohmann::ordered_json face_json(const FaceResult& f) {
  nlohmann::ordered_json j;
  const cv::Rect2f& b = f.detection.box;
  j["box"] = {r2(b.x), r2(b.y), r2(b.width), r2(b.height)};
  j["score"] = r2(f.detection.score);
  j["quality"] = quality_name(f.pose.quality);
  if (f.pose.quality != PoseQuality::kNone) {
    j["yaw_deg"] = r2(rad_to_deg(f.pose.yaw_rad));
    j["pitch_deg"] = r2(rad_to_deg(f.pose.pitch_rad));
    j["roll_deg"] = r2(rad_to_deg(f.pose.roll_rad));
    j["sight_yaw_deg"] = r2(rad_to_deg(f.pose.sight_yaw_rad));
    j["sight_pitch_deg"] = r2(rad_to_deg(f.pose.sight_pitch_rad));
    j["distance_m"] = r2(f.pose.position_m.norm());
    j["reprojection_px"] = r2(f.pose.reprojection_px);
  }
  j["frontal"] = f.frontal;
  j["confidence"] = r2(f.confidence);
  return j;
}

std::string face_text(const FaceResult& f) {
  const cv::Rect2f& b = f.detection.box;
  std::string s = fmt::format("  box=[{:.0f},{:.0f},{:.0f},{:.0f}] score={:.2f}", b.x, b.y,
                              b.width, b.height, f.detection.score);
  if (f.pose.quality != PoseQuality::kNone)
    s += fmt::format(" yaw={:.1f} pitch={:.1f} roll={:.1f} deg ({}) dist={:.2f} m",
                     rad_to_deg(f.pose.yaw_rad), rad_to_deg(f.pose.pitch_rad),
                     rad_to_deg(f.pose.roll_rad), quality_name(f.pose.quality),
                     f.pose.position_m.norm());
  s += fmt::format(" frontal={} confidence={:.2f}", f.frontal, f.confidence);
  return s;
}

void print_frame(const HeadOptions& o, const std::string& source, int frame, const cv::Mat& img,
                 const std::vector<FaceResult>& faces, const HeadObservation* head) {
  if (o.json) {
    nlohmann::ordered_json j;
    j["source"] = source;
    if (frame >= 0) j["frame"] = frame;
    j["width"] = img.cols;
    j["height"] = img.rows;
    j["faces"] = nlohmann::ordered_json::array();
    for (const FaceResult& f : faces) j["faces"].push_back(face_json(f));
    if (head) {
      nlohmann::ordered_json h{{"visible", head->visible}};
      if (head->visible) {
        h["x"] = r2(head->x_m);
        h["y"] = r2(head->y_m);
        h["z"] = r2(head->z_m);
        h["yaw_deg"] = r2(rad_to_deg(head->yaw_rad));
        h["pitch_deg"] = r2(rad_to_deg(head->pitch_rad));
        h["roll_deg"] = r2(rad_to_deg(head->roll_rad));
        h["confidence"] = r2(head->confidence);
      }
      j["head"] = std::move(h);
    }
    std::cout << j.dump() << "\n";
    return;
  }
  std::cout << source;
  if (frame >= 0) std::cout << " #" << frame;
  std::cout << ": " << faces.size() << (faces.size() == 1 ? " face" : " faces") << "\n";
  for (const FaceResult& f : faces) std::cout << face_text(f) << "\n";
}

double mean_ms(const std::function<void()>& f, int n) {
  f();  // warm-up (allocations, dnn initialisation)
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) f();
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::milli>(t1 - t0).count() / n;
}

void bench(const HeadOptions& o, HeadTracker& tracker, const Config& config, const cv::Mat& img,
           const std::string& source) {
  const CameraIntrinsics k = camera_intrinsics(config.vision.camera, img.cols, img.rows);
  tracker.reset();
  tracker.update(img, Nanos{0}, k);
  std::int64_t t = 0;
  const double track_ms = mean_ms(
      [&] { tracker.update(img, Nanos{t += 33'000'000}, k); }, o.bench_frames);
  const bool tracking = tracker.tracking();
  const double search_ms = mean_ms(
      [&] {
        tracker.reset();
        tracker.update(img, Nanos{t += 33'000'000}, k);
      },
      std::max(5, o.bench_frames / 5));
  std::cout << fmt::format(
      "{} ({}x{}): tracking {:.2f} ms/frame ({:.0f} fps){}, searching {:.2f} ms/frame ({:.0f} "
      "fps), 1 thread\n",
      source, img.cols, img.rows, track_ms, 1000.0 / track_ms, tracking ? "" : " [no face]",
      search_ms, 1000.0 / search_ms);
}

int run_head(const HeadOptions& o) {
  const std::string me = "eyecontact head";
  const std::optional<Config> loaded = apps::load_tool_config(o.config);
  if (!loaded) return eyecontact::kExitConfig;
  const Config& config = *loaded;
  if (o.bench) cv::setNumThreads(1);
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
    std::cerr << me << ": cannot read images or videos without the media plugin: " << why << "\n";
    return eyecontact::kExitFailure;
  }
  int status = 0;
  for (const std::string& in : o.inputs) {
    const bool sequence = in.find('%') != std::string::npos;
    if (!sequence && media->can_read_image(in)) {
      const cv::Mat img = media->read_image(in);
      if (img.empty()) {
        std::cerr << me << ": cannot read image '" << in << "'\n";
        status = 1;
        continue;
      }
      if (o.bench) {
        bench(o, *tracker, config, img, in);
        continue;
      }
      const CameraIntrinsics k = camera_intrinsics(config.vision.camera, img.cols, img.rows);
      print_frame(o, in, -1, img, tracker->analyzer().analyze_still(img, k), nullptr);
      continue;
    }
    if (in.find('%') == std::string::npos && !std::filesystem::exists(in)) {
      std::cerr << me << ": '" << in << "' does not exist\n";
      status = 1;
      continue;
    }
    const auto cap = media->new_reader();
    if (!cap->open_file(in, sequence)) {
      std::cerr << me << ": cannot open '" << in << "' as an image, a video or an image sequence\n";
      status = 1;
      continue;
    }
    double fps = cap->fps();
    if (!(fps > 0.0 && fps < 1000.0)) fps = config.vision.camera.fps;
    tracker->reset();
    cv::Mat frame;
    for (int i = 0; cap->grab() && cap->retrieve(frame); ++i) {
      if (o.bench) {
        bench(o, *tracker, config, frame, fmt::format("{} #{}", in, i));
        break;
      }
      const CameraIntrinsics k = camera_intrinsics(config.vision.camera, frame.cols, frame.rows);
      const HeadFrame hf = tracker->update(frame, from_seconds(i / fps), k);
      print_frame(o, in, i, frame, hf.faces, &hf.observation);
    }
  }
  return status;
}

}  // namespace

EYECONTACT_COMMAND(add_head) {
  static HeadOptions o;
  static eyecontact::apps::HeadBenchmarkOptions b;
  static eyecontact::apps::PoseTrainCommandOptions tr;
  auto* cmd = root.add_subcommand(
      "head", "find faces and head poses in images or videos (HDTM/FDM pipeline)");
  auto* inputs = cmd->add_option(
      "IMAGE_OR_VIDEO", o.inputs,
      "images, videos, or image sequences (printf pattern, e.g. img/%04d.png)");
  auto* benchmark = cmd->add_option(
      "--benchmark", b.kind,
      "rendered: the single-frame head pose against exact truth on rendered heads, per 5° of "
      "true yaw (docs/vision.md); with --json one object {bins: [{yaw_deg, n, detected, "
      "mae_yaw_deg, mae_pitch_deg, mae_roll_deg, correct_side, …}], summary}");
  benchmark->check(CLI::IsMember({"rendered"}))->excludes(inputs);
  cmd->add_option("--detector", b.detector, "with --benchmark: the detector (default vision.detector)")
      ->check(CLI::IsMember({"blazeface", "haar", "lbp"}))
      ->needs(benchmark);
  cmd->add_flag("--quick", b.quick,
                "with --benchmark: a coarse grid (yaw every 15°, pitch −15/0/15°, roll 0, 1 and 2 m)")
      ->needs(benchmark);
  cmd->add_option("--distance", b.distances_m,
                  "with --benchmark: a distance in m instead of the grid's 1, 2, 3 (repeatable)")
      ->check(CLI::Range(0.4, 8.0))
      ->needs(benchmark);
  cmd->add_option("--textures", b.textures, "with --benchmark: how many portraits (default 3)")
      ->check(CLI::Range(1, 16))
      ->needs(benchmark);
  cmd->add_option("--portrait", b.portraits,
                  "with --benchmark: a portrait to texture the head with, instead of the packaged "
                  "ones (repeatable)")
      ->check(CLI::ExistingFile)
      ->needs(benchmark);
  cmd->add_option("--jobs", b.jobs,
                  "with --benchmark or --train-pose: worker threads (default: one per core)")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--seed", b.seed, "with --benchmark: the looks' and placements' seed")
      ->needs(benchmark);
  cmd->add_option("--save-frames", b.save_frames,
                  "with --benchmark: write some rendered frames as PNG into this folder")
      ->needs(benchmark);
  cmd->add_option("--save-every", b.save_every, "with --save-frames: every Nth frame (default 97)")
      ->check(CLI::Range(1, 1000000))
      ->needs(benchmark);
  cmd->add_option("--pose", b.pose, "with --benchmark: the pose solver (default vision.pose)")
      ->check(CLI::IsMember({"learned", "pnp"}))
      ->needs(benchmark);
  cmd->add_option("--pose-model", b.pose_model,
                  "with --benchmark: a learned-pose model file (from --train-pose) instead of the "
                  "built-in one (implies --pose learned)")
      ->check(CLI::ExistingFile)
      ->needs(benchmark);
  auto* train = cmd->add_option(
      "--train-pose", tr.out,
      "render heads textured from packaged face photos other than the benchmark's, train the "
      "learned pose on them and write the model to this file (docs/vision.md)");
  train->excludes(inputs)->excludes(benchmark);
  cmd->add_option("--train-frames", tr.frames, "with --train-pose: rendered frames (default 28000)")
      ->check(CLI::Range(10, 1000000))
      ->needs(train);
  cmd->add_option("--train-epochs", tr.epochs, "with --train-pose: training epochs (default 150)")
      ->check(CLI::Range(1, 100000))
      ->needs(train);
  cmd->add_option("--train-hidden", tr.hidden,
                  "with --train-pose: hidden layer sizes, comma-separated (default 64,64)")
      ->delimiter(',')
      ->check(CLI::Range(2, 1024))
      ->needs(train);
  cmd->add_flag("--train-all-features", tr.all_features,
                "with --train-pose: the network also sees the landmarks' and keypoints' "
                "coordinates and the detector box, not only the two PnP poses")
      ->needs(train);
  cmd->add_option("--train-seed", tr.seed,
                  "with --train-pose: the poses', looks' and weights' seed (default 11)")
      ->needs(train);
  cmd->add_option("--train-samples", tr.samples,
                  "with --train-pose: a samples file, read when it exists (no rendering), written "
                  "otherwise")
      ->needs(train);
  cmd->add_option("--config", o.config,
                  "YAML config (the vision section); default: the embedded robot config");
  cmd->add_flag("--json", o.json,
                "one JSON object per image or frame: {source, frame, width, height, faces: [{box, "
                "score, quality, yaw_deg, pitch_deg, roll_deg, sight_yaw_deg, sight_pitch_deg, "
                "distance_m, reprojection_px, frontal, confidence}], head (videos)}");
  cmd->add_flag("--bench", o.bench,
                "time the per-frame cost on each image (or a video's first frame), tracking and "
                "searching, one thread");
  cmd->add_option("--bench-frames", o.bench_frames, "frames timed per input with --bench")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->footer(
      "\nAngles are camera-relative (0 = facing the camera; yaw > 0 toward the person's left, "
      "pitch > 0 up, roll > 0 counter-clockwise in the image); sight_* are relative to the line "
      "of sight to the camera (what the FDM thresholds). quality: fine (68 landmarks + PnP), "
      "coarse (keypoints or profile; a yaw range, not a measurement), none (detection only). "
      "The head of a video is in the room frame (frames.camera, vision.camera.pitch_deg).\n"
      "Exit codes: 0 ok; 1 an input cannot be read; 2 bad command line; 78 config error; 79 a "
      "model file is missing (run tools/fetch-models).");
  cmd->callback([&ctx, benchmark, inputs, train] {
    if (train->count() > 0) {
      tr.config = o.config;
      tr.jobs = b.jobs;
      ctx.exit_code = eyecontact::apps::run_pose_training(tr);
    } else if (benchmark->count() > 0) {
      b.config = o.config;
      b.json = o.json;
      ctx.exit_code = eyecontact::apps::run_head_benchmark(b);
    } else if (inputs->count() == 0) {
      std::cerr << "eyecontact head: give IMAGE_OR_VIDEO... or --benchmark rendered (--help)\n";
      ctx.exit_code = eyecontact::kExitUsage;
    } else {
      ctx.exit_code = run_head(o);
    }
  });
}
