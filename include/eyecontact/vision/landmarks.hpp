#pragma once
// HDTM step 2: 68 facial landmarks (iBUG 300-W layout) with dlib's ensemble-of-regression-trees
// shape predictor (Kazemi & Sullivan 2014), the model of Debian's libdlib-data
// (/usr/share/dlib/shape_predictor_68_face_landmarks.dat, ≈1.8 ms a face here). Licence note: the
// model was trained on iBUG 300-W, whose terms exclude commercial use (README "Vision").
// dlib stays inside src/vision/landmarks.cpp. fit() is const and re-entrant.

#include <array>
#include <memory>
#include <string>

#include <opencv2/core/mat.hpp>

namespace eyecontact::vision {

class Dlib68Landmarker {
 public:
  // Loads the model (≈0.5 s, 100 MB); throws ModelError naming vision.models.dlib68.
  explicit Dlib68Landmarker(const std::string& model_path);
  ~Dlib68Landmarker();
  Dlib68Landmarker(const Dlib68Landmarker&) = delete;
  Dlib68Landmarker& operator=(const Dlib68Landmarker&) = delete;

  // The landmarks of the face in `box`, which must follow dlib's HOG-detector box convention
  // (see FaceAnalyzer for the mapping from BlazeFace and cascade boxes), turned upright by
  // `roll_rad` (the image's counter-clockwise tilt of the face, e.g. from the eye keypoints)
  // before the fit. `gray` is 8-bit.
  std::array<cv::Point2f, 68> fit(const cv::Mat& gray, const cv::Rect2f& box,
                                  double roll_rad = 0.0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace eyecontact::vision
