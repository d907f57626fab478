#include "eyecontact/vision/landmarks.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include <opencv2/imgproc.hpp>

#include <dlib/image_processing/shape_predictor.h>
#include <dlib/opencv/cv_image.h>
#include <dlib/serialize.h>
#include <fmt/format.h>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/vision/face_detector.hpp"

namespace eyecontact::vision {

namespace {

constexpr std::array<int, 68> kMirror = [] {
  std::array<int, 68> m{};
  for (int i = 0; i < 68; ++i) m[static_cast<std::size_t>(i)] = i;  // nose bridge, centre line
  const auto pair = [&m](int a, int b) {
    m[static_cast<std::size_t>(a)] = b;
    m[static_cast<std::size_t>(b)] = a;
  };
  for (int i = 0; i < 8; ++i) pair(i, 16 - i);    // jaw
  for (int i = 17; i < 22; ++i) pair(i, 43 - i);  // brows
  pair(31, 35);                                   // nostrils
  pair(32, 34);
  pair(36, 45);  // eyes: corners, upper and lower lids
  pair(37, 44);
  pair(38, 43);
  pair(39, 42);
  pair(40, 47);
  pair(41, 46);
  pair(48, 54);  // outer lips
  pair(49, 53);
  pair(50, 52);
  pair(55, 59);
  pair(56, 58);
  pair(60, 64);  // inner lips
  pair(61, 63);
  pair(65, 67);
  return m;
}();

using Predictor = dlib::shape_predictor;

// One model per resolved path, shared while any landmarker or preload handle holds it.
std::shared_ptr<const Predictor> load_shared(const std::string& model_path) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const Predictor>> cache;
  const std::string path = resolve_model_path(model_path, "vision.models.dlib68");
  const std::lock_guard<std::mutex> lock(mutex);
  if (auto p = cache[path].lock()) return p;
  auto predictor = std::make_shared<Predictor>();
  try {
    dlib::deserialize(path) >> *predictor;
  } catch (const std::exception& e) {
    throw ModelError(fmt::format("vision.models.dlib68: cannot load '{}': {}", path, e.what()));
  }
  if (predictor->num_parts() != 68)
    throw ModelError(fmt::format("vision.models.dlib68: '{}' has {} landmarks, expected 68", path,
                                 predictor->num_parts()));
  std::shared_ptr<const Predictor> shared = std::move(predictor);
  cache[path] = shared;
  return shared;
}

}  // namespace

int mirrored_landmark(int index) { return kMirror[static_cast<std::size_t>(index)]; }

struct Dlib68Landmarker::Impl {
  std::shared_ptr<const Predictor> predictor;
};

Dlib68Landmarker::Dlib68Landmarker(const std::string& model_path, bool mirror_average)
    : impl_(std::make_unique<Impl>()), mirror_average_(mirror_average) {
  impl_->predictor = load_shared(model_path);
}

Dlib68Landmarker::~Dlib68Landmarker() = default;

std::shared_ptr<const void> preload_dlib68(const std::string& model_path) {
  return load_shared(model_path);
}

std::array<cv::Point2f, 68> Dlib68Landmarker::fit(const cv::Mat& gray, const cv::Rect2f& box,
                                                  double roll_rad) const {
  // The predictor sees an upright face (it was trained on upright faces; a tilted head is turned
  // back by the detector's roll) at a size of at least kMinFacePx: dlib returns integer pixel
  // positions of its input, and at 160 px that rounding alone was 0.3–0.4° of pitch noise on a
  // 70-px face (landmarks.hpp).
  constexpr float kMinFacePx = 320.0f;
  std::array<cv::Point2f, 68> out{};
  if (box.width < 4.0f || box.height < 4.0f) return out;
  const double scale = std::clamp(static_cast<double>(kMinFacePx / box.width), 1.0, 8.0);
  const int side = static_cast<int>(std::ceil(2.0 * box.width * scale));
  const cv::Point2f centre(box.x + 0.5f * box.width, box.y + 0.5f * box.height);
  cv::Mat m = cv::getRotationMatrix2D(centre, -rad_to_deg(roll_rad), scale);
  // The box centre lands on the crop's centre, (side − 1) / 2 in pixel-centre coordinates, so
  // that flipping the crop mirrors it about the face's centre.
  m.at<double>(0, 2) += 0.5 * (side - 1) - centre.x;
  m.at<double>(1, 2) += 0.5 * (side - 1) - centre.y;
  cv::Mat crop;
  cv::warpAffine(gray, crop, m, cv::Size(side, side), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  // A square of the box's size about the crop's centre; symmetric under x → side − 1 − x.
  const long half = std::lround(0.5 * box.width * scale);
  const long lo = side / 2 - half, hi = (side - 1) - lo;
  const dlib::rectangle rect(lo, lo, hi, hi);
  const Predictor& predictor = *impl_->predictor;
  std::array<cv::Point2d, 68> p{};
  {
    const dlib::full_object_detection shape = predictor(dlib::cv_image<unsigned char>(crop), rect);
    for (unsigned long i = 0; i < 68 && i < shape.num_parts(); ++i)
      p[i] = cv::Point2d(static_cast<double>(shape.part(i).x()),
                         static_cast<double>(shape.part(i).y()));
  }
  if (mirror_average_) {
    cv::Mat flipped;
    cv::flip(crop, flipped, 1);
    const dlib::full_object_detection shape =
        predictor(dlib::cv_image<unsigned char>(flipped), rect);
    for (std::size_t i = 0; i < 68 && i < shape.num_parts(); ++i) {
      const dlib::point q = shape.part(static_cast<unsigned long>(kMirror[i]));
      const cv::Point2d back(static_cast<double>(side - 1 - q.x()), static_cast<double>(q.y()));
      p[i] = 0.5 * (p[i] + back);
    }
  }
  cv::Mat inv;
  cv::invertAffineTransform(m, inv);
  const cv::Matx23d a(inv);
  for (std::size_t i = 0; i < 68; ++i)
    out[i] = cv::Point2f(static_cast<float>(a(0, 0) * p[i].x + a(0, 1) * p[i].y + a(0, 2)),
                         static_cast<float>(a(1, 0) * p[i].x + a(1, 1) * p[i].y + a(1, 2)));
  return out;
}

}  // namespace eyecontact::vision
