#pragma once
// Training data for the learned head pose (vision/pose_regressor.hpp): rendered heads at random
// poses, textured from face photos other than the benchmark's portraits, run through the HDTM's
// single-frame path (FaceAnalyzer::analyze with vision.pose: pnp, so the features do not depend
// on the model being trained), each face found on the rendered head paired with its true
// sight-relative angles. `eyecontact head --train-pose` writes the model; the built-in one
// (src/vision/pose_model.inc) was made by it (docs/vision.md, "The learned pose").

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "eyecontact/sim/head_renderer.hpp"
#include "eyecontact/vision/face_analyzer.hpp"
#include "eyecontact/vision/pose_regressor.hpp"

namespace eyecontact::sim {

// Face photos Debian packages (tools/install-deps installs them) that are not among the
// benchmark's portraits (packaged_portraits): the training textures' sources, by name and path.
const std::vector<std::pair<std::string, std::string>>& training_photos();

// Textures from every face in `bgr` that is at least `min_face_px` wide and near frontal (the
// fit's |yaw| and |pitch| ≤ 25°), named name_1, name_2, …
std::vector<FaceTexture> textures_from_photo(vision::FaceAnalyzer& analyzer, const std::string& name,
                                             const cv::Mat& bgr, int min_face_px = 60);

struct PoseTrainingOptions {
  int frames = 12000;  // rendered frames (each gives at most one sample)
  std::uint64_t seed = 7;
  double max_yaw_deg = 90, max_pitch_deg = 35, max_roll_deg = 25;
  double min_distance_m = 0.8, max_distance_m = 3.3;
  int width_px = 640, height_px = 480;
};
struct PoseTrainingStats {
  int frames = 0, samples = 0, missed = 0, elsewhere = 0;  // elsewhere: a face not on the head
};

// One training sample: a face's features and its true sight-relative angles (yaw, pitch, and
// the roll less the eye line's tilt).
struct PoseSample {
  vision::PoseFeatureVector x;
  Eigen::Vector3d y;
};

// The samples, rendered on as many threads as there are analyzers (pose: pnp). Deterministic for
// a seed whatever the thread count (frame i's pose, look and texture are functions of i).
std::vector<PoseSample> render_pose_samples(
    const std::vector<FaceTexture>& textures, const std::vector<vision::FaceAnalyzer*>& analyzers,
    const vision::CameraIntrinsics& k, const PoseTrainingOptions& options,
    PoseTrainingStats* stats = nullptr);

// Training on samples; each sample is also used mirrored. Deterministic for a seed.
struct PoseTrainOptions {
  std::vector<int> hidden{64, 64};
  int epochs = 150;
  int batch = 128;
  double learning_rate = 2e-3;
  double weight_decay = 1e-5;
  // Input noise (a fresh draw per sample and epoch): the points' coordinates in spread units and
  // the PnP angles in radians. It keeps the network smooth: a dlib fit moves by 1–2 % of the
  // face between frames, and a network trained on exact inputs turns that into degrees.
  double point_noise = 0.04, angle_noise = 0.03, keypoint_angle_noise = 0.06;
  // Which features the network may use: only the two PnP poses (the others' weights stay zero;
  // the built-in model), or all of them (the landmarks and the box too: a little better on
  // rendered heads, much less steady on real photos; docs/vision.md).
  bool use_points = false;
  std::uint64_t seed = 1;
};
struct PoseTrainReport {
  double train_rmse_deg = 0.0;  // over the (mirrored and not) training samples, yaw
  int samples = 0;
};
vision::PoseRegressor train_pose_regressor(const std::vector<PoseSample>& samples,
                                           const PoseTrainOptions& options,
                                           PoseTrainReport* report = nullptr);

}  // namespace eyecontact::sim
