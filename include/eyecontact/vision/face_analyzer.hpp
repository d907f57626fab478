#pragma once
// One frame in, faces out: detection (BlazeFace or a cascade) → landmarks (dlib 68, or BlazeFace's
// keypoints on the permissive path) → pose (solvePnP on the generic face) → confidence and the
// FDM's "frontal" verdict. The functional core of the HDTM and the FDM: no clock, no threads, no
// state between calls, so a frame always gives the same answer. One analyzer per thread.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "eyecontact/core/config.hpp"
#include "eyecontact/vision/face_detector.hpp"
#include "eyecontact/vision/landmarks.hpp"
#include "eyecontact/vision/pose_regressor.hpp"
#include "eyecontact/vision/types.hpp"

namespace eyecontact::vision {

struct AnalyzerOptions {
  // Defaults are the config's (vision.*); head() and fdm() are the mappings.
  FaceDetectorKind detector = VisionConfig{}.detector;
  LandmarkKind landmarks = VisionConfig{}.landmarks;
  bool profile_fallback = VisionConfig{}.profile_fallback;
  bool far_face_search = VisionConfig{}.far_face_search;  // BlazeFace's back model (search)
  VisionModelsConfig models;
  float score_threshold = static_cast<float>(VisionConfig{}.score_threshold);
  int min_face_px = VisionConfig{}.min_face_px;
  double wide_yaw_rad = VisionConfig{}.wide_yaw_rad;
  double profile_yaw_rad = deg_to_rad(70.0);   // what a profile-cascade hit reports
  double frontal_max_yaw_rad = FdmConfig{}.max_yaw_rad;
  double frontal_max_pitch_rad = FdmConfig{}.max_pitch_rad;
  // dlib 68: average the fit with the fit on the mirrored face (Dlib68Landmarker;
  // vision.mirror_landmarks).
  bool mirror_average = VisionConfig{}.mirror_landmarks;
  // The pose from the landmarks: the learned regressor (needs dlib68 and BlazeFace's keypoints;
  // without them, PnP) or PnP alone (vision.pose). `pose_model`: a model file instead of the
  // built-in one (`eyecontact head --benchmark --pose-model`; empty: built in).
  PoseSolverKind pose = VisionConfig{}.pose;
  std::string pose_model;
  // How many of the fine search tiles (FaceAnalyzer::search) one call looks at: 0 all of them (a
  // still image, the single-frame benchmark); video takes the next ones in turn each frame, so
  // that a frame without a face costs about a camera period (kVideoFineTilesPerFrame). With the
  // far-face search on, video looks at no tiles (it is the search) and a still image at all of
  // them after it.
  int fine_tiles_per_frame = 0;
  static constexpr int kVideoFineTilesPerFrame = 6;

  // The head tracker's options, and the forehead camera's (its own detector and thresholds).
  static AnalyzerOptions head(const VisionConfig& v);
  static AnalyzerOptions fdm(const VisionConfig& v);
};

// The models an analyzer with these options loads, by their key under vision.models, in load
// order: the detector's (blazeface, haar or lbp), then dlib68 (landmarks: dlib68), then profile
// (profile_fallback). Nothing else is ever loaded.
std::vector<std::string> models_of(const AnalyzerOptions& options);

class FaceAnalyzer {
 public:
  explicit FaceAnalyzer(const AnalyzerOptions& options);  // loads the models; throws ModelError
  ~FaceAnalyzer();

  // Every face in `region` (default: the whole image; when BlazeFace finds no face there, the
  // far-face search and/or overlapping tiles follow, as fine_tiles_per_frame and
  // far_face_search say), largest first. `image`: 8-bit BGR or gray.
  std::vector<FaceResult> analyze(const cv::Mat& image, const CameraIntrinsics& k,
                                  std::optional<cv::Rect> region = std::nullopt);
  // A still image (a photo, one frame on its own: the single-frame benchmark): every search tile
  // whatever fine_tiles_per_frame says, and, when no face is found, the profile cascade over the
  // whole image (find_profiles). Largest first.
  std::vector<FaceResult> analyze_still(const cv::Mat& image, const CameraIntrinsics& k);
  // Profile-cascade hits in `region` (both sides), with a coarse pose. Empty when the fallback
  // is off.
  std::vector<FaceResult> find_profiles(const cv::Mat& image, const CameraIntrinsics& k,
                                        const cv::Rect& region);
  // The dlib box for a detector box (dlib's predictor was trained on its HOG detector's boxes).
  cv::Rect2f landmark_box(const FaceBox& face) const;
  bool is_frontal(const HeadPose& pose) const;
  const AnalyzerOptions& options() const { return options_; }
  FaceDetector& detector() { return *detector_; }
  // The models this analyzer loaded (keys under vision.models, in load order).
  const std::vector<std::string>& models() const { return models_; }

 private:
  FaceResult analyze_face(const cv::Mat& gray, const FaceBox& face, const CameraIntrinsics& k);
  std::vector<FaceResult> analyze_boxes(const cv::Mat& image, const CameraIntrinsics& k,
                                        const std::vector<FaceBox>& boxes);
  std::vector<FaceBox> search(const cv::Mat& image, bool every_fine_tile);
  // The back model's faces in the whole frame, each confirmed by the front model up close.
  std::vector<FaceBox> far_faces(const cv::Mat& image);
  // Whether a small face from a fine tile is found again in a closer view about it.
  bool confirmed_small(const cv::Mat& image, const FaceBox& face);
  std::size_t fine_cursor_ = 0;  // the next fine tile (fine_tiles_per_frame)

  AnalyzerOptions options_;
  std::unique_ptr<FaceDetector> detector_;
  std::unique_ptr<BlazeFaceDetector> far_;
  std::unique_ptr<Dlib68Landmarker> landmarker_;
  std::unique_ptr<CascadeFaceDetector> profile_;
  std::optional<PoseRegressor> own_regressor_;   // from options.pose_model
  const PoseRegressor* regressor_ = nullptr;      // vision.pose: learned
  std::vector<std::string> models_;
  cv::Mat gray_;
  cv::Mat mirrored_;  // far_faces: the mirrored view
};

}  // namespace eyecontact::vision
