// The media plugin (include/eyecontact/media/media.hpp): OpenCV's videoio, imgcodecs and highgui
// behind the Plugin table. Built as the module eyecontact-media.so; it links OpenCV only (no
// project library, so it shares no globals with the program that loads it).
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "eyecontact/media/media.hpp"

namespace eyecontact::media {

namespace {

class OpenCvReader final : public VideoReader {
 public:
  bool open_device(const std::string& device, int width_px, int height_px,
                   double fps) override {
    return guarded([&] {
      const bool index = !device.empty() && device.find_first_not_of("0123456789") == std::string::npos;
      const bool ok = index ? cap_.open(std::stoi(device), cv::CAP_V4L2)
                            : cap_.open(device, cv::CAP_V4L2);
      if (ok) {
        cap_.set(cv::CAP_PROP_FOURCC, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'));
        cap_.set(cv::CAP_PROP_FRAME_WIDTH, width_px);
        cap_.set(cv::CAP_PROP_FRAME_HEIGHT, height_px);
        cap_.set(cv::CAP_PROP_FPS, fps);
        cap_.set(cv::CAP_PROP_BUFFERSIZE, 1);
      }
      return ok && cap_.isOpened();
    });
  }
  bool open_stream(const std::string& url, int timeout_ms) override {
    return guarded([&] {
      return cap_.open(url, cv::CAP_FFMPEG,
                       {cv::CAP_PROP_OPEN_TIMEOUT_MSEC, timeout_ms,
                        cv::CAP_PROP_READ_TIMEOUT_MSEC, timeout_ms}) &&
             cap_.isOpened();
    });
  }
  bool open_file(const std::string& path, bool sequence) override {
    // A missing file would make CAP_ANY ask every backend in turn (GStreamer, FFmpeg, the image
    // sequence reader, gphoto2's USB scan): one answer instead.
    if (!sequence && ::access(path.c_str(), R_OK) != 0) {
      error_ = path + ": " + std::strerror(errno);
      return false;
    }
    return guarded([&] {
      return cap_.open(path, sequence ? cv::CAP_IMAGES : cv::CAP_ANY) && cap_.isOpened();
    });
  }
  bool is_open() const override { return cap_.isOpened(); }
  bool grab() override {
    return guarded([&] { return cap_.grab(); });
  }
  bool retrieve(cv::Mat& image) override {
    return guarded([&] { return cap_.retrieve(image) && !image.empty(); });
  }
  void release() override {
    guarded([&] {
      cap_.release();
      return true;
    });
  }
  int width_px() const override { return static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_WIDTH)); }
  int height_px() const override {
    return static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_HEIGHT));
  }
  double fps() const override { return cap_.get(cv::CAP_PROP_FPS); }
  std::string last_error() const override { return error_; }

 private:
  template <class F>
  bool guarded(F&& f) {
    try {
      error_.clear();
      return f();
    } catch (const cv::Exception& e) {
      error_ = e.what();
      return false;
    } catch (const std::exception& e) {  // std::stoi of a huge index
      error_ = e.what();
      return false;
    }
  }

  cv::VideoCapture cap_;
  std::string error_;
};

class OpenCvWriter final : public VideoWriter {
 public:
  explicit OpenCvWriter(cv::VideoWriter w) : w_(std::move(w)) {}
  void write(const cv::Mat& bgr) override { w_.write(bgr); }
  void release() override { w_.release(); }

 private:
  cv::VideoWriter w_;
};

class OpenCvWindow final : public Window {
 public:
  explicit OpenCvWindow(std::string name) : name_(std::move(name)) {}
  ~OpenCvWindow() override {
    try {
      cv::destroyWindow(name_);
      cv::waitKey(1);
    } catch (const cv::Exception&) {
    }
  }
  OpenCvWindow(const OpenCvWindow&) = delete;
  OpenCvWindow& operator=(const OpenCvWindow&) = delete;
  void show(const cv::Mat& image) override {
    cv::imshow(name_, image);
    cv::waitKey(1);  // lets the GUI toolkit draw
  }

 private:
  std::string name_;
};

std::unique_ptr<VideoReader> new_reader() { return std::make_unique<OpenCvReader>(); }

std::unique_ptr<VideoWriter> open_mjpeg(const std::string& path, double fps, int width_px,
                                        int height_px) {
  try {
    cv::VideoWriter w;
    if (!w.open(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                cv::Size(width_px, height_px), true))
      return nullptr;
    return std::make_unique<OpenCvWriter>(std::move(w));
  } catch (const cv::Exception&) {
    return nullptr;
  }
}

bool write_image(const std::string& path, const cv::Mat& image) {
  try {
    return cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    return false;
  }
}

cv::Mat read_image(const std::string& path) {
  try {
    return cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    return {};
  }
}

bool can_read_image(const std::string& path) {
  try {
    return cv::haveImageReader(path);
  } catch (const cv::Exception&) {
    return false;
  }
}

std::unique_ptr<Window> open_window(const std::string& name, int width_px, int height_px) {
  // Frames are rendered at the projector's resolution: no aspect-ratio bars, no toolbar. Without
  // a window manager (a bare X server on the robot, Xvfb) "full screen" is only a hint, so the
  // window is also placed at the origin with the frame's size.
  cv::namedWindow(name, cv::WINDOW_NORMAL | cv::WINDOW_FREERATIO | cv::WINDOW_GUI_NORMAL);
  auto window = std::make_unique<OpenCvWindow>(name);
  cv::moveWindow(name, 0, 0);
  cv::resizeWindow(name, width_px, height_px);
  cv::setWindowProperty(name, cv::WND_PROP_FULLSCREEN, cv::WINDOW_FULLSCREEN);
  return window;
}

const Plugin kPlugin{kAbi,        &new_reader,     &open_mjpeg, &write_image,
                     &read_image, &can_read_image, &open_window};

}  // namespace

}  // namespace eyecontact::media

extern "C" __attribute__((visibility("default"))) const eyecontact::media::Plugin*
eyecontact_media_plugin() {
  return &eyecontact::media::kPlugin;
}
