#pragma once
// Real photos shipped by Debian packages (none has head-pose ground truth).
// tools/install-deps installs python3-skimage, python-matplotlib-data and opencv-doc.

#include <gtest/gtest.h>

#include <string>

#include <opencv2/imgcodecs.hpp>

namespace eyecontact::vision::photos {

inline const std::string kSkimage = "/usr/lib/python3/dist-packages/skimage/data/";
inline const std::string kOpencvHtml = "/usr/share/doc/opencv-doc/opencv4/html/";
inline const std::string kOpencvData = "/usr/share/doc/opencv-doc/examples/data/";
inline const std::string kAstronaut = kSkimage + "astronaut.png";      // NASA, public domain
inline const std::string kCamera = kSkimage + "camera.png";            // looking down, semi-profile
inline const std::string kGraceHopper =
    "/usr/share/matplotlib/mpl-data/sample_data/grace_hopper.jpg";     // US Navy, public domain
inline const std::string kHelen1 = kOpencvHtml + "227943776_1.jpg";  // HELEN, turned right
inline const std::string kHelen2 = kOpencvHtml + "230501201_1.jpg";  // HELEN, turned right

inline cv::Mat load(const std::string& path) {
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  EXPECT_FALSE(m.empty()) << path << " is missing: run tools/install-deps (Debian packages "
                          << "python3-skimage, python-matplotlib-data, opencv-doc)";
  return m;
}

}  // namespace eyecontact::vision::photos
