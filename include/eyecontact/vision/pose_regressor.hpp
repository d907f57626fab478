#pragma once
// HDTM step 3b (vision.pose: learned; opt-in): the learned head pose. The 68-point fit plus
// solvePnP on the mean face reads a turned head as turned less (at 40° of yaw the PnP pose says
// ≈ 26°, even from an ideal box: beyond ≈ 35° dlib places the midline and near-side points as if
// the head were turned less), and beyond ≈ 50° the fit saturates while BlazeFace's six keypoints
// keep some geometry. Both errors are systematic, so a small network that sees the PnP poses of
// the fit and of the keypoints (and, if trained so, the landmarks and the box, made independent
// of image position, scale and in-plane tilt) maps them to the head's angles relative to the line
// of sight better than either pose alone.
//
// The network is a multilayer perceptron (tanh hidden layers, linear output) trained on rendered
// heads of known pose (sim/pose_training.hpp; `eyecontact head --train-pose`), textured from
// photos other than the benchmark's portraits. Its outputs are mirror-equivariant by
// construction: the answer is the mean of the network on the face and, mirrored back, on its
// mirror image. Every rendered head has the mean face's shape, so what it learned is how PnP on
// the mean face errs on the mean face; docs/vision.md ("The learned pose") says what that does
// on real photos, which is why it is not the default.
// Pure functions and a const model: one regressor may serve several threads.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "eyecontact/vision/head_pose.hpp"
#include "eyecontact/vision/types.hpp"

namespace eyecontact::vision {

// What the regressor sees of one face: 68 landmarks and 6 keypoints (x, y each), the detector's
// box (centre x, y, side), each point relative to the landmarks' centroid in units of their RMS
// spread and turned so that the eye line is level (image y up); and the PnP poses of the fit and
// of the keypoints (sight yaw, pitch, and roll less the eye line's tilt).
inline constexpr int kPoseFeatures = 2 * 68 + 2 * static_cast<int>(kBlazeKeypoints) + 3 + 6;
// Where each part starts: the landmarks, the keypoints, the box, the fit's pose, the keypoints'.
inline constexpr int kPoseFeatureKeypoints = 2 * 68;
inline constexpr int kPoseFeatureBox = kPoseFeatureKeypoints + 2 * static_cast<int>(kBlazeKeypoints);
inline constexpr int kPoseFeatureFitPose = kPoseFeatureBox + 3;
inline constexpr int kPoseFeatureKeypointPose = kPoseFeatureFitPose + 3;
using PoseFeatureVector = Eigen::Matrix<double, kPoseFeatures, 1>;

struct PoseFeatures {
  PoseFeatureVector x;
  double eye_roll_rad = 0.0;  // the eye line's counter-clockwise tilt that was taken out
};

// The features of a face with landmarks and keypoints; nullopt for a degenerate fit (all points
// on one spot).
std::optional<PoseFeatures> pose_features(const FaceBox& face,
                                          const std::array<cv::Point2f, 68>& landmarks,
                                          const HeadPose& fit, const HeadPose& keypoint_pose);
// The features of the mirror image of the same face.
PoseFeatureVector mirror_features(const PoseFeatureVector& x);

class PoseRegressor {
 public:
  // The model text (as save() writes it). Throws std::runtime_error naming what is wrong.
  static PoseRegressor parse(const std::string& text, const std::string& origin);
  static PoseRegressor load(const std::string& path);
  // The model built into the program (src/vision/pose_model.inc).
  static const PoseRegressor& builtin();

  // Sight-relative yaw, pitch, roll of the face (head_pose.hpp; mirror-equivariant).
  SightAngles predict(const PoseFeatures& f) const;
  std::string save() const;  // the model as text

  struct Layer {
    Eigen::MatrixXd w;  // out × in
    Eigen::VectorXd b;
  };
  // Standardisation of the inputs (x − mean) / scale, the layers (tanh between them), and the
  // outputs' scale.
  Eigen::VectorXd input_mean, input_scale;
  std::vector<Layer> layers;
  Eigen::Vector3d output_scale = Eigen::Vector3d::Ones();
  std::string provenance;  // one line: how the model was made

  Eigen::Vector3d raw(const PoseFeatureVector& x) const;  // the network, without the mirror
};

}  // namespace eyecontact::vision
