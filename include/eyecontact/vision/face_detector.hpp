#pragma once
// Face detectors (HDTM step 1, FDM): BlazeFace (MediaPipe short-range, ONNX through OpenCV dnn;
// a box and six keypoints, ≈3 ms at 128×128 on one core) and OpenCV's Haar/LBP cascades (the
// paper's baseline). Deterministic: the same image gives the same faces. Not thread-safe: one
// detector per thread (cv::dnn::Net and CascadeClassifier keep scratch state).

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "eyecontact/vision/types.hpp"

namespace eyecontact::vision {

// A model file that cannot be found or loaded; the message names the config key, the paths
// tried and how to fetch the file (tools/fetch-models).
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where a model path from the config is looked for, in order: an absolute path as given; a
// relative one in `config_dir` (the config file's folder, VisionModelsConfig::config_dir; skipped
// when empty), the current directory, $EYECONTACT_MODEL_DIR (the path, then its file name), the
// installed data folder <prefix>/share/eyecontact (found from the running executable, so that
// /usr/bin and /usr/local/bin installs both work; also the configured install prefix's), then the
// source tree (where tools/fetch-models puts them).
std::vector<std::string> model_search_paths(const std::string& path,
                                            const std::string& config_dir = {});
// The first of model_search_paths that is a file. Throws ModelError naming `key`, the paths tried
// and how to fetch the model when none is.
std::string resolve_model_path(const std::string& path, std::string_view key,
                               const std::string& config_dir = {});

class FaceDetector {
 public:
  virtual ~FaceDetector() = default;
  // Faces inside `region` (image pixels; clipped to the image), boxes in full-image pixels,
  // best first. `image` is 8-bit BGR or gray.
  virtual std::vector<FaceBox> detect(const cv::Mat& image, const cv::Rect& region) = 0;
  // True when a small face in a large frame is better found in overlapping tiles (BlazeFace's
  // 128×128 input); cascades scan every scale themselves.
  virtual bool wants_tiles() const { return false; }
  virtual std::string_view name() const = 0;
};

struct BlazeFaceOptions {
  // face_detection_front_128x128_barracuda.onnx (short range) or
  // face_detection_back_256x256_barracuda.onnx (smaller faces, farther away), whose input side
  // (128 or 256) `input_side` says; the constructor checks that the model runs on it. `key`: the
  // config key named in errors.
  std::string model_path;
  std::string key = "vision.models.blazeface";
  int input_side = 128;
  float score_threshold = 0.75f; // MediaPipe's default
  float nms_iou = 0.3f;
  float min_face_px = 20.0f;
};

// MediaPipe BlazeFace short-range ("front") model: input 1×128×128×3 NHWC RGB in [-1, 1],
// 896 anchors (16×16×2 at stride 8, 8×8×6 at stride 16), 16 regressors each (box dx, dy, w, h
// and 6 keypoints), weighted non-maximum suppression as in MediaPipe.
class BlazeFaceDetector final : public FaceDetector {
 public:
  explicit BlazeFaceDetector(const BlazeFaceOptions& options);  // throws ModelError
  ~BlazeFaceDetector() override;
  std::vector<FaceBox> detect(const cv::Mat& image, const cv::Rect& region) override;
  bool wants_tiles() const override { return true; }
  std::string_view name() const override { return "blazeface"; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct CascadeOptions {
  std::string model_path;           // a haarcascade_*.xml or lbpcascade_*.xml
  int min_face_px = 40;
  double scale_factor = 1.1;
  int min_neighbors = 3;
  std::string name = "haar";
};

// OpenCV CascadeClassifier (Viola–Jones Haar or LBP). Boxes only, score 1.
class CascadeFaceDetector final : public FaceDetector {
 public:
  explicit CascadeFaceDetector(const CascadeOptions& options);  // throws ModelError
  ~CascadeFaceDetector() override;
  std::vector<FaceBox> detect(const cv::Mat& image, const cv::Rect& region) override;
  std::string_view name() const override { return name_; }
  // Also runs on the mirrored region (for the profile cascade, which knows one side only);
  // hits of that pass have `profile_mirrored` set.
  std::vector<FaceBox> detect_both_sides(const cv::Mat& image, const cv::Rect& region);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string name_;
};

// Intersection over union of two boxes.
float iou(const cv::Rect2f& a, const cv::Rect2f& b);

}  // namespace eyecontact::vision
