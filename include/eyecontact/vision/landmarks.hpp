#pragma once
// HDTM step 2: 68 facial landmarks (iBUG 300-W layout) with dlib's ensemble-of-regression-trees
// shape predictor (Kazemi & Sullivan 2014), the model of Debian's libdlib-data
// (/usr/share/dlib/shape_predictor_68_face_landmarks.dat; ≈1.8 ms a fit on an idle core, 3.5–4 ms
// with the 2-core machine loaded). Licence note: the
// model was trained on iBUG 300-W, whose terms exclude commercial use (docs/vision.md).
// dlib stays inside src/vision/landmarks.cpp. fit() is const and re-entrant.
//
// The predictor is neither mirror-symmetric nor smooth in its input: on grace_hopper.jpg the
// mirrored face, in an exactly mirrored box, gets a fit 9° apart in PnP pitch, and box shifts of
// 1–3 % move the brows and jaw by 2–3.5 px (SD, of a 190-px face). Two measures against it:
//  - mirror averaging (default): fit() also runs the predictor on the mirrored crop, maps those
//    points back (with the left/right relabelling of the 68 points) and returns the mean of both
//    fits, which is mirror-equivariant up to the detector's box and less noisy;
//  - the face is resampled to ≥ 320 px before the fit (dlib returns whole pixels of its input).
// Together they cut the per-frame pitch noise of a still 70-px face under camera noise from
// 0.4–2.9° to 0.2–1.4° SD (docs/vision.md). Cost: one more predictor run, ≈3.5 ms here (the
// predictor is memory-bound: every run reads a leaf of each of its thousands of trees).
//
// The model file (100 MB, ≈0.6 s to read) is loaded once per process and shared by every
// landmarker of that file (the HDTM's and the FDM's threads); dlib's shape_predictor is safe to
// call from several threads at once.

#include <array>
#include <memory>
#include <string>

#include <opencv2/core/mat.hpp>

namespace eyecontact::vision {

// The iBUG 68-point index of the mirror-image landmark (0 ↔ 16 on the jaw, 36 ↔ 45 the outer
// eye corners, 30 the nose tip onto itself, …).
int mirrored_landmark(int index);

class Dlib68Landmarker {
 public:
  // Loads the model (or shares the one loaded already); `model_path` as resolve_model_path
  // takes it. Throws ModelError naming vision.models.dlib68.
  explicit Dlib68Landmarker(const std::string& model_path, bool mirror_average = true);
  ~Dlib68Landmarker();
  Dlib68Landmarker(const Dlib68Landmarker&) = delete;
  Dlib68Landmarker& operator=(const Dlib68Landmarker&) = delete;

  // The landmarks of the face in `box`, which must follow dlib's HOG-detector box convention
  // (see FaceAnalyzer for the mapping from BlazeFace and cascade boxes), turned upright by
  // `roll_rad` (the image's counter-clockwise tilt of the face, e.g. from the eye keypoints)
  // before the fit. `gray` is 8-bit.
  std::array<cv::Point2f, 68> fit(const cv::Mat& gray, const cv::Rect2f& box,
                                  double roll_rad = 0.0) const;
  bool mirror_average() const { return mirror_average_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool mirror_average_;
};

// Keeps the 68-point model of `model_path` loaded while the handle lives, so that landmarkers
// made later (e.g. by the daemon's Devices, after the session clock has started) find it in
// memory. Throws ModelError like the constructor.
std::shared_ptr<const void> preload_dlib68(const std::string& model_path);

}  // namespace eyecontact::vision
