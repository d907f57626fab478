// `eyecontact head --benchmark rendered [--json] …`: the HDTM's single-frame head pose against
// exact truth, on heads rendered at known poses (sim::HeadRenderer, sim::HeadBenchmark): yaw
// −90…90° in 5° steps × pitch {−30, −15, 0, 15, 30}° × roll {−20, 0, 20}° × distance {1, 2, 3} m
// × the packaged portraits as textures. Prints per 5° bin of true yaw the detection rate, the
// mean absolute error and bias of each angle and the share of frames on the correct side, then
// the summary against the targets (docs/vision.md, "Rendered benchmark").

#include "head_benchmark.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>

#include "eyecontact/core/exit_code.hpp"
#include "eyecontact/core/geometry.hpp"
#include "eyecontact/media/media.hpp"
#include "eyecontact/sim/head_benchmark.hpp"
#include "eyecontact/sim/pose_training.hpp"
#include "eyecontact/vision/head_tracker.hpp"
#include "tool_config.hpp"

namespace eyecontact::apps {

namespace {

// Worker threads: the option, or one per core.
int worker_count(int jobs) {
  return jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// One analyzer per worker thread on the single-frame path: the search of a still image, every
// tile after the far-face search (in video the far-face search is the search, or with it off the
// fine tiles are spread over frames). Throws ModelError.
std::vector<std::unique_ptr<vision::FaceAnalyzer>> single_frame_analyzers(vision::AnalyzerOptions ao,
                                                                          int workers) {
  ao.fine_tiles_per_frame = 0;
  std::vector<std::unique_ptr<vision::FaceAnalyzer>> out;
  for (int j = 0; j < workers; ++j) out.push_back(std::make_unique<vision::FaceAnalyzer>(ao));
  return out;
}

double r2(double v) { return std::round(v * 100.0) / 100.0; }
double r3(double v) { return std::round(v * 1000.0) / 1000.0; }

}  // namespace

int run_head_benchmark(const HeadBenchmarkOptions& o) {
  const std::string me = "eyecontact head --benchmark";
  if (o.kind != "rendered") {
    std::cerr << me << ": unknown benchmark '" << o.kind << "' (allowed: rendered)\n";
    return kExitUsage;
  }
  std::optional<Config> loaded = load_tool_config(o.config);
  if (!loaded) return kExitConfig;
  Config config = *loaded;
  if (o.detector == "haar") config.vision.detector = FaceDetectorKind::kHaar;
  else if (o.detector == "lbp") config.vision.detector = FaceDetectorKind::kLbp;
  else if (o.detector == "blazeface") config.vision.detector = FaceDetectorKind::kBlazeFace;
  if (!o.pose_model.empty()) config.vision.pose = PoseSolverKind::kLearned;  // a model to measure
  if (o.pose == "pnp") config.vision.pose = PoseSolverKind::kPnp;
  else if (o.pose == "learned") config.vision.pose = PoseSolverKind::kLearned;
  const std::string detector_name = config.vision.detector == FaceDetectorKind::kHaar  ? "haar"
                                    : config.vision.detector == FaceDetectorKind::kLbp ? "lbp"
                                                                                       : "blazeface";
  cv::setNumThreads(1);
  std::string why;
  const media::Plugin* media = media::plugin(&why);
  if (media == nullptr) {
    std::cerr << me << ": cannot read the portraits without the media plugin: " << why << "\n";
    return kExitFailure;
  }
  const int jobs = worker_count(o.jobs);
  std::vector<std::unique_ptr<vision::FaceAnalyzer>> analyzers;
  std::unique_ptr<vision::FaceAnalyzer> portrait_analyzer;
  try {
    vision::AnalyzerOptions ao = vision::AnalyzerOptions::head(config.vision);
    ao.pose_model = o.pose_model;
    ao.fine_tiles_per_frame = 0;  // the portraits' analyzer below searches as a still image too
    analyzers = single_frame_analyzers(ao, jobs);
    // Textures: BlazeFace + dlib on the portrait, whatever detector is benchmarked.
    vision::AnalyzerOptions po = ao;
    po.detector = FaceDetectorKind::kBlazeFace;
    portrait_analyzer = std::make_unique<vision::FaceAnalyzer>(po);
  } catch (const vision::ModelError& e) {
    std::cerr << me << ": " << e.what() << "\n";
    return kExitModel;
  }
  std::vector<std::pair<std::string, std::string>> sources;
  for (const std::string& f : o.portraits)
    sources.emplace_back(std::filesystem::path(f).stem().string(), f);
  if (sources.empty()) sources = sim::packaged_portraits();
  std::vector<sim::FaceTexture> textures;
  for (const auto& [name, path] : sources) {
    if (static_cast<int>(textures.size()) >= o.textures) break;
    const cv::Mat img = std::filesystem::exists(path) ? media->read_image(path) : cv::Mat();
    if (img.empty()) {
      std::cerr << me << ": warning: portrait " << path << " cannot be read; skipped\n";
      continue;
    }
    std::optional<sim::FaceTexture> t = sim::texture_from_photo(*portrait_analyzer, name, img);
    if (!t) {
      std::cerr << me << ": warning: no face with landmarks in " << path << "; skipped\n";
      continue;
    }
    textures.push_back(std::move(*t));
  }
  if (textures.empty()) {
    std::cerr << me << ": no portrait to texture the head with\n";
    return kExitFailure;
  }
  sim::HeadBenchmarkGrid grid;
  grid.seed = o.seed;
  if (o.quick) {
    grid.yaw_deg.clear();
    for (int y = -90; y <= 90; y += 15) grid.yaw_deg.push_back(y);
    grid.pitch_deg = {-15, 0, 15};
    grid.roll_deg = {0};
    grid.distance_m = {1, 2};
  }
  if (!o.distances_m.empty()) grid.distance_m = o.distances_m;
  const vision::CameraIntrinsics k =
      vision::camera_intrinsics(config.vision.camera, grid.width_px, grid.height_px);
  std::vector<sim::HeadEstimator> estimators;
  for (auto& a : analyzers) estimators.push_back(sim::hdtm_estimator(*a));
  if (!o.save_frames.empty()) std::filesystem::create_directories(o.save_frames);
  const sim::HeadBenchmark bench(grid, k);
  const std::size_t total = grid.frames(textures.size());
  std::cerr << me << ": " << total << " frames (" << grid.yaw_deg.size() << " yaws × "
            << grid.pitch_deg.size() << " pitches × " << grid.roll_deg.size() << " rolls × "
            << grid.distance_m.size() << " distances × " << textures.size() << " textures), "
            << detector_name << ", " << jobs << " thread(s)\n";
  const auto t0 = std::chrono::steady_clock::now();
  const auto samples = bench.run(
      textures, estimators,
      [&](std::size_t i, const cv::Mat& frame, const sim::HeadBenchmarkSample& s) {
        if (o.save_frames.empty() || i % static_cast<std::size_t>(o.save_every) != 0) return;
        const std::string f = fmt::format(
            "{}/{:05d}_{}_y{:+03.0f}_p{:+03.0f}_r{:+03.0f}_d{:.0f}.png", o.save_frames, i,
            textures[static_cast<std::size_t>(s.texture)].name, s.yaw_deg, s.pitch_deg,
            s.roll_deg, s.distance_m);
        media->write_image(f, frame);
      });
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto bins = sim::HeadBenchmark::bins(samples);
  const sim::HeadBenchmarkSummary sum = sim::HeadBenchmark::summary(samples);
  // The summary per distance (the face's size decides detection and landmark precision).
  std::vector<std::pair<double, sim::HeadBenchmarkSummary>> by_distance;
  for (const double d : grid.distance_m) {
    std::vector<sim::HeadBenchmarkSample> at;
    for (const auto& x : samples)
      if (x.distance_m == d) at.push_back(x);
    by_distance.emplace_back(d, sim::HeadBenchmark::summary(at));
  }
  if (o.json) {
    nlohmann::ordered_json j;
    j["benchmark"] = "rendered";
    j["detector"] = detector_name;
    j["pose"] = config.vision.pose == PoseSolverKind::kPnp ? "pnp" : "learned";
    j["frames"] = samples.size();
    j["textures"] = nlohmann::ordered_json::array();
    for (const auto& t : textures) j["textures"].push_back(t.name);
    j["bins"] = nlohmann::ordered_json::array();
    for (const auto& b : bins) {
      j["bins"].push_back({{"yaw_deg", b.yaw_deg},
                           {"n", b.n},
                           {"detected", r3(b.detected_rate())},
                           {"fine", b.n ? r3(static_cast<double>(b.fine) / b.n) : 0.0},
                           {"mae_yaw_deg", r2(b.mae_yaw_deg)},
                           {"mae_pitch_deg", r2(b.mae_pitch_deg)},
                           {"mae_roll_deg", r2(b.mae_roll_deg)},
                           {"bias_yaw_deg", r2(b.bias_yaw_deg)},
                           {"bias_pitch_deg", r2(b.bias_pitch_deg)},
                           {"bias_roll_deg", r2(b.bias_roll_deg)},
                           {"correct_side", r3(b.correct_side())}});
    }
    j["summary"] = {{"detected_within_45", r3(sum.detected_45)},
                    {"mae_yaw_within_45_deg", r2(sum.mae_yaw_45)},
                    {"mae_pitch_within_45_deg", r2(sum.mae_pitch_45)},
                    {"mae_roll_within_45_deg", r2(sum.mae_roll_45)},
                    {"mae_yaw_within_75_deg", r2(sum.mae_yaw_75)},
                    {"correct_side_beyond_75", r3(sum.correct_side_beyond_75)},
                    {"yaw_within_15_beyond_75", r3(sum.within_15_beyond_75)},
                    {"mae_yaw_beyond_75_deg", r2(sum.mae_yaw_beyond_75)},
                    {"seconds", r2(secs)}};
    j["by_distance"] = nlohmann::ordered_json::array();
    for (const auto& [d, m] : by_distance)
      j["by_distance"].push_back({{"distance_m", d},
                                  {"detected_within_45", r3(m.detected_45)},
                                  {"mae_yaw_within_45_deg", r2(m.mae_yaw_45)},
                                  {"mae_pitch_within_45_deg", r2(m.mae_pitch_45)},
                                  {"mae_roll_within_45_deg", r2(m.mae_roll_45)},
                                  {"mae_yaw_within_75_deg", r2(m.mae_yaw_75)},
                                  {"correct_side_beyond_75", r3(m.correct_side_beyond_75)}});
    std::cout << j.dump() << "\n";
    return kExitOk;
  }
  std::cout << fmt::format("rendered head-pose benchmark: {} frames, detector {}, pose {}, textures",
                           samples.size(), detector_name,
                           config.vision.pose == PoseSolverKind::kPnp ? "pnp" : "learned");
  for (const auto& t : textures) std::cout << " " << t.name;
  std::cout << fmt::format(", {:.1f} s\n", secs);
  std::cout << "  yaw    n  detected  fine   MAE yaw pitch  roll   bias yaw pitch  roll  correct side\n";
  for (const auto& b : bins)
    std::cout << fmt::format("{:+5.0f} {:4d}   {:5.1f}%  {:5.1f}%  {:6.2f} {:5.2f} {:5.2f}    {:+6.2f} {:+5.2f} {:+5.2f}   {:5.1f}%\n",
                             b.yaw_deg, b.n, 100.0 * b.detected_rate(),
                             b.n ? 100.0 * b.fine / b.n : 0.0, b.mae_yaw_deg, b.mae_pitch_deg,
                             b.mae_roll_deg, b.bias_yaw_deg, b.bias_pitch_deg, b.bias_roll_deg,
                             100.0 * b.correct_side());
  std::cout << fmt::format(
      "|yaw| <= 45: detected {:.1f}% (target >= 95), MAE yaw {:.2f} pitch {:.2f} roll {:.2f} deg "
      "(target <= 3)\n|yaw| <= 75: MAE yaw {:.2f} deg (target <= 6)\n|yaw| > 75: correct side "
      "{:.1f}% (target >= 95), yaw within 15 deg {:.1f}%, MAE yaw {:.2f} deg\n",
      100.0 * sum.detected_45, sum.mae_yaw_45, sum.mae_pitch_45, sum.mae_roll_45, sum.mae_yaw_75,
      100.0 * sum.correct_side_beyond_75, 100.0 * sum.within_15_beyond_75, sum.mae_yaw_beyond_75);
  for (const auto& [d, m] : by_distance)
    std::cout << fmt::format(
        "at {:.1f} m: |yaw| <= 45 detected {:.1f}%, MAE yaw {:.2f} pitch {:.2f} roll {:.2f}; "
        "|yaw| <= 75 MAE yaw {:.2f}; |yaw| > 75 correct side {:.1f}%\n",
        d, 100.0 * m.detected_45, m.mae_yaw_45, m.mae_pitch_45, m.mae_roll_45, m.mae_yaw_75,
        100.0 * m.correct_side_beyond_75);
  return kExitOk;
}

namespace {

// The samples file: "eyecontact-pose-samples 1 N", then per sample the features and the three
// targets as raw little-endian doubles.
constexpr const char* kSamplesMagic = "eyecontact-pose-samples 1";

bool read_samples(const std::string& path, std::vector<sim::PoseSample>& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::string magic;
  std::size_t n = 0;
  std::getline(in, magic);
  if (magic != kSamplesMagic || !(in >> n) || in.get() != '\n' || n > 10'000'000) return false;
  out.resize(n);
  for (auto& s : out) {
    in.read(reinterpret_cast<char*>(s.x.data()), sizeof(double) * vision::kPoseFeatures);
    in.read(reinterpret_cast<char*>(s.y.data()), sizeof(double) * 3);
  }
  return static_cast<bool>(in);
}

void write_samples(const std::string& path, const std::vector<sim::PoseSample>& samples) {
  std::ofstream out(path, std::ios::binary);
  out << kSamplesMagic << "\n" << samples.size() << "\n";
  for (const auto& s : samples) {
    out.write(reinterpret_cast<const char*>(s.x.data()), sizeof(double) * vision::kPoseFeatures);
    out.write(reinterpret_cast<const char*>(s.y.data()), sizeof(double) * 3);
  }
}

}  // namespace

int run_pose_training(const PoseTrainCommandOptions& o) {
  const std::string me = "eyecontact head --train-pose";
  std::optional<Config> loaded = load_tool_config(o.config);
  if (!loaded) return kExitConfig;
  Config config = *loaded;
  config.vision.pose = PoseSolverKind::kPnp;  // the features never depend on a learned model
  config.vision.detector = FaceDetectorKind::kBlazeFace;
  config.vision.landmarks = LandmarkKind::kDlib68;
  cv::setNumThreads(1);
  std::vector<sim::PoseSample> samples;
  std::string textures_line;
  sim::PoseTrainingStats stats;
  const auto t0 = std::chrono::steady_clock::now();
  if (!o.samples.empty() && read_samples(o.samples, samples)) {
    std::cerr << me << ": " << samples.size() << " samples read from " << o.samples << "\n";
  } else {
    if (!o.samples.empty() && std::filesystem::exists(o.samples))
      std::cerr << me << ": warning: " << o.samples
                << " is not a samples file of this version; rendering anew and replacing it\n";
    std::string why;
    const media::Plugin* media = media::plugin(&why);
    if (media == nullptr) {
      std::cerr << me << ": cannot read the photos without the media plugin: " << why << "\n";
      return kExitFailure;
    }
    std::vector<std::unique_ptr<vision::FaceAnalyzer>> analyzers;
    try {
      analyzers = single_frame_analyzers(vision::AnalyzerOptions::head(config.vision),
                                         worker_count(o.jobs));
    } catch (const vision::ModelError& e) {
      std::cerr << me << ": " << e.what() << "\n";
      return kExitModel;
    }
    std::vector<sim::FaceTexture> textures;
    for (const auto& [name, path] : sim::training_photos()) {
      const cv::Mat img = std::filesystem::exists(path) ? media->read_image(path) : cv::Mat();
      if (img.empty()) {
        std::cerr << me << ": warning: photo " << path << " cannot be read; skipped\n";
        continue;
      }
      for (auto& t : sim::textures_from_photo(*analyzers.front(), name, img)) {
        textures_line += (textures_line.empty() ? "" : " ") + t.name;
        textures.push_back(std::move(t));
      }
    }
    if (textures.empty()) {
      std::cerr << me << ": no training photo gave a texture\n";
      return kExitFailure;
    }
    std::cerr << me << ": " << textures.size() << " textures: " << textures_line << "\n";
    sim::PoseTrainingOptions to;
    to.frames = o.frames;
    to.seed = o.seed;
    const vision::CameraIntrinsics k =
        vision::camera_intrinsics(config.vision.camera, to.width_px, to.height_px);
    std::vector<vision::FaceAnalyzer*> ptrs;
    for (auto& a : analyzers) ptrs.push_back(a.get());
    samples = sim::render_pose_samples(textures, ptrs, k, to, &stats);
    std::cerr << fmt::format("{}: {} frames rendered, {} samples ({} without a face, {} with a face "
                             "elsewhere)\n",
                             me, stats.frames, stats.samples, stats.missed, stats.elsewhere);
    if (!o.samples.empty()) write_samples(o.samples, samples);
  }
  sim::PoseTrainOptions po;
  po.epochs = o.epochs;
  po.hidden = o.hidden;
  po.use_points = o.all_features;
  po.seed = o.seed;
  sim::PoseTrainReport report;
  vision::PoseRegressor model;
  try {
    model = sim::train_pose_regressor(samples, po, &report);
  } catch (const std::invalid_argument& e) {
    std::cerr << me << ": " << e.what() << "\n";
    return kExitFailure;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  model.provenance = fmt::format(
      "eyecontact head --train-pose: {} samples (and their mirror images) from {} rendered frames, "
      "seed {}, {} epochs, hidden {}, inputs {}; training RMSE yaw {:.2f} deg",
      report.samples, stats.frames > 0 ? std::to_string(stats.frames) : std::string("(a samples file's)"),
      o.seed, po.epochs, fmt::join(po.hidden, "x"), po.use_points ? "all" : "the two PnP poses",
      report.train_rmse_deg);
  std::ofstream out(o.out);
  out << model.save();
  if (!out) {
    std::cerr << me << ": cannot write " << o.out << "\n";
    return kExitFailure;
  }
  std::cerr << fmt::format("{}: wrote {} ({} samples, training RMSE yaw {:.2f} deg, {:.0f} s)\n", me,
                           o.out, report.samples, report.train_rmse_deg, secs);
  return kExitOk;
}

}  // namespace eyecontact::apps
