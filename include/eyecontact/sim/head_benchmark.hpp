#pragma once
// The rendered head-pose benchmark: the HDTM's per-frame pose against exact truth over a grid of
// rendered heads (HeadRenderer), binned by true yaw. A single frame each (no tracking, no
// filter): what one camera frame tells the SRM.
//
// What it can show: the pipeline's geometry (detector range, landmark fit, PnP, the wide-yaw
// fallbacks) against a head whose shape is exactly the PnP model's, under varied light, blur,
// noise, background, distance and roll. What it cannot: a real person's shape differs from the
// mean face (the model error that dominates on real heads), real skin, hair, glasses and
// expressions, and the texture is a photo stretched over the mesh (its own lighting baked in,
// nothing behind the ears). docs/vision.md reports it beside the invariants on real photos.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "eyecontact/sim/head_renderer.hpp"
#include "eyecontact/sim/random.hpp"
#include "eyecontact/vision/face_analyzer.hpp"

namespace eyecontact::sim {

struct HeadBenchmarkGrid {
  std::vector<double> yaw_deg;       // default −90…90 in 5° steps
  std::vector<double> pitch_deg{-30, -15, 0, 15, 30};
  std::vector<double> roll_deg{-20, 0, 20};
  std::vector<double> distance_m{1, 2, 3};
  int width_px = 640, height_px = 480;
  std::uint64_t seed = 1;  // looks and the head's place in the image
  HeadBenchmarkGrid();
  std::size_t frames(std::size_t textures) const {
    return yaw_deg.size() * pitch_deg.size() * roll_deg.size() * distance_m.size() * textures;
  }
};

// One rendered frame and what the estimator made of it.
struct HeadBenchmarkSample {
  double yaw_deg = 0, pitch_deg = 0, roll_deg = 0, distance_m = 0;
  int texture = 0;
  bool detected = false;  // a pose (fine or coarse)
  vision::PoseQuality quality = vision::PoseQuality::kNone;
  double est_yaw_deg = 0, est_pitch_deg = 0, est_roll_deg = 0;
};

// Per 5° bin of true yaw. Errors over the detected frames; rates over all frames.
struct HeadBenchmarkBin {
  double yaw_deg = 0;
  int n = 0, detected = 0, fine = 0, correct_side_n = 0;
  double mae_yaw_deg = 0, mae_pitch_deg = 0, mae_roll_deg = 0;
  double bias_yaw_deg = 0, bias_pitch_deg = 0, bias_roll_deg = 0;
  double detected_rate() const { return n ? static_cast<double>(detected) / n : 0.0; }
  // Frames whose estimated yaw has the true yaw's sign (undetected ones count as wrong); 1 at 0°.
  double correct_side() const { return n ? static_cast<double>(correct_side_n) / n : 0.0; }
};

struct HeadBenchmarkSummary {
  // |true yaw| ≤ 45°: detection, and the MAE of each angle.
  double detected_45 = 0, mae_yaw_45 = 0, mae_pitch_45 = 0, mae_roll_45 = 0;
  double mae_yaw_75 = 0;                          // |true yaw| ≤ 75°
  double correct_side_beyond_75 = 0;              // |true yaw| > 75°
  double within_15_beyond_75 = 0;                 // … share of frames with |yaw error| ≤ 15°
  double mae_yaw_beyond_75 = 0;
};

// What the pipeline reports for one frame: the target face's pose, if any.
using HeadEstimator =
    std::function<std::optional<vision::HeadPose>(const cv::Mat&, const vision::CameraIntrinsics&)>;

// Portraits Debian packages (tools/install-deps installs them), by name and path: near-frontal
// faces of different people, lighting and size, the rendered heads' textures.
const std::vector<std::pair<std::string, std::string>>& packaged_portraits();

// The HDTM's single-frame path: FaceAnalyzer::analyze on the whole frame, the largest face; when
// there is none and the profile fallback is on, the profile cascade on the whole frame.
HeadEstimator hdtm_estimator(vision::FaceAnalyzer& analyzer);

// A texture from a photo of one face: the analyzer's largest face must have 68 landmarks
// (std::nullopt otherwise).
std::optional<FaceTexture> texture_from_photo(vision::FaceAnalyzer& analyzer, std::string name,
                                              const cv::Mat& bgr);

// A head position at `distance_m` on a ray up to 8° left or right and 5° up or down of the
// optical axis (camera body frame), drawn from `rng` (two draws).
Eigen::Vector3d head_position_near_axis(Random& rng, double distance_m);

// The pose a grid point is rendered at: the head at `distance_m` on a ray a little off the
// optical axis (seeded), with camera-relative yaw, pitch and roll.
vision::HeadPose benchmark_pose(const HeadBenchmarkGrid& g, double yaw_deg, double pitch_deg,
                                double roll_deg, double distance_m, std::uint64_t frame_seed);

class HeadBenchmark {
 public:
  HeadBenchmark(HeadBenchmarkGrid grid, const vision::CameraIntrinsics& k);
  // Renders and estimates every grid point for every texture. `estimators` holds one per worker
  // thread (each with its own analyzer); frames are dealt out in a fixed order and the samples
  // come back in grid order, so the result does not depend on the number of workers.
  // `on_frame(index, image, sample)`, when set, sees each frame (e.g. to save some); it is called
  // from the workers, under a lock.
  std::vector<HeadBenchmarkSample> run(
      const std::vector<FaceTexture>& textures, const std::vector<HeadEstimator>& estimators,
      const std::function<void(std::size_t, const cv::Mat&, const HeadBenchmarkSample&)>&
          on_frame = {}) const;

  static std::vector<HeadBenchmarkBin> bins(const std::vector<HeadBenchmarkSample>& samples);
  static HeadBenchmarkSummary summary(const std::vector<HeadBenchmarkSample>& samples);

 private:
  HeadBenchmarkGrid grid_;
  vision::CameraIntrinsics k_;
};

}  // namespace eyecontact::sim
