#pragma once
// A forehead "camera" for FDM tests: an image sequence of Debian's photos — frontal portraits,
// then frames of dlib's face-free video (objects on a table), each at the camera's 640×480.

#include <algorithm>
#include <string>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "photos.hpp"
#include "test_support/temp_dir.hpp"

namespace eyecontact::vision::fdm_frames {

inline const std::string kVideoFrames = "/usr/share/doc/libdlib19.1/examples/video_frames/";

// A 640×480 camera frame with a portrait in it (a face of about 110 px, a person at ≈1 m).
inline cv::Mat portrait_frame(const std::string& path) {
  cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(40, 40, 40));
  const cv::Mat p = photos::load(path);
  if (p.empty()) return frame;
  const double s = 300.0 / p.rows;
  cv::Mat small;
  cv::resize(p, small, cv::Size(), s, s, cv::INTER_AREA);
  small = small(cv::Rect(0, 0, std::min(small.cols, 400), small.rows));
  small.copyTo(frame(cv::Rect(120, 90, small.cols, small.rows)));
  return frame;
}

// A frame of dlib's face-free video (320×240), at the camera's 640×480.
inline cv::Mat empty_frame(int n) {
  const cv::Mat f = photos::load(fmt::format("{}frame_{:06d}.jpg", kVideoFrames, 100 + n));
  cv::Mat big(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  if (!f.empty()) cv::resize(f, big, big.size(), 0, 0, cv::INTER_LINEAR);
  return big;
}

// frames/f000.png …: `faces` frontal portraits (grace_hopper, astronaut alternating), then
// `empty` frames of the face-free video. Returns the sequence pattern.
inline std::string write_sequence(const test_support::TempDir& dir, int faces, int empty) {
  int n = 0;
  for (int i = 0; i < faces; ++i)
    cv::imwrite(fmt::format("{}/f{:03d}.png", dir.path(), n++),
                portrait_frame(i % 2 == 0 ? photos::kGraceHopper : photos::kAstronaut));
  for (int i = 0; i < empty; ++i)
    cv::imwrite(fmt::format("{}/f{:03d}.png", dir.path(), n++), empty_frame(i));
  return dir.path() + "/f%03d.png";
}

}  // namespace eyecontact::vision::fdm_frames
