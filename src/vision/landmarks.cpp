#include "eyecontact/vision/landmarks.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include <dlib/image_processing/shape_predictor.h>
#include <dlib/opencv/cv_image.h>
#include <dlib/serialize.h>
#include <fmt/format.h>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/vision/face_detector.hpp"

namespace eyecontact::vision {

struct Dlib68Landmarker::Impl {
  dlib::shape_predictor predictor;
};

Dlib68Landmarker::Dlib68Landmarker(const std::string& model_path)
    : impl_(std::make_unique<Impl>()) {
  const std::string path = resolve_model_path(model_path, "vision.models.dlib68");
  try {
    dlib::deserialize(path) >> impl_->predictor;
  } catch (const std::exception& e) {
    throw ModelError(fmt::format("vision.models.dlib68: cannot load '{}': {}", path, e.what()));
  }
  if (impl_->predictor.num_parts() != 68)
    throw ModelError(fmt::format("vision.models.dlib68: '{}' has {} landmarks, expected 68", path,
                                 impl_->predictor.num_parts()));
}

Dlib68Landmarker::~Dlib68Landmarker() = default;

std::array<cv::Point2f, 68> Dlib68Landmarker::fit(const cv::Mat& gray, const cv::Rect2f& box,
                                                  double roll_rad) const {
  // The predictor sees an upright face (it was trained on upright faces; a tilted head is turned
  // back by the detector's roll) at a size of at least kMinFacePx: dlib returns integer pixel
  // positions, and on a small face that rounding alone is about a degree of pose.
  constexpr float kMinFacePx = 160.0f;
  std::array<cv::Point2f, 68> out{};
  if (box.width < 4.0f || box.height < 4.0f) return out;
  const double scale = std::clamp(static_cast<double>(kMinFacePx / box.width), 1.0, 4.0);
  const int side = static_cast<int>(std::ceil(2.0 * box.width * scale));
  const cv::Point2f centre(box.x + 0.5f * box.width, box.y + 0.5f * box.height);
  cv::Mat m = cv::getRotationMatrix2D(centre, -rad_to_deg(roll_rad), scale);
  m.at<double>(0, 2) += 0.5 * side - centre.x;
  m.at<double>(1, 2) += 0.5 * side - centre.y;
  cv::Mat crop;
  cv::warpAffine(gray, crop, m, cv::Size(side, side), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  const double half = 0.5 * box.width * scale;
  const dlib::cv_image<unsigned char> image(crop);
  const dlib::rectangle rect(std::lround(0.5 * side - half), std::lround(0.5 * side - half),
                             std::lround(0.5 * side + half) - 1, std::lround(0.5 * side + half) - 1);
  const dlib::full_object_detection shape = impl_->predictor(image, rect);
  cv::Mat inv;
  cv::invertAffineTransform(m, inv);
  const cv::Matx23d a(inv);
  for (unsigned long i = 0; i < 68 && i < shape.num_parts(); ++i) {
    const double x = static_cast<double>(shape.part(i).x()), y = static_cast<double>(shape.part(i).y());
    out[i] = cv::Point2f(static_cast<float>(a(0, 0) * x + a(0, 1) * y + a(0, 2)),
                         static_cast<float>(a(1, 0) * x + a(1, 1) * y + a(1, 2)));
  }
  return out;
}

}  // namespace eyecontact::vision
