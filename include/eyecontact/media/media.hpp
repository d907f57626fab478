#pragma once
// media: OpenCV's image and video input/output and its windows, in a plugin loaded on demand.
//
// Debian's OpenCV builds its videoio, imgcodecs and highgui modules against GStreamer, FFmpeg,
// GDAL, DICOM, Qt and more: linked into eyecontactd they would map about 230 further shared
// libraries into every process, and their relocation costs ≈ 0.25 s of CPU before main() — more
// than a whole simulated session. The daemon needs them only for a real camera, the eye window
// on the projector, eyes.avi and PNG snapshots. So those calls live in the plugin
// `eyecontact-media.so` (src/media/opencv_media.cpp), which media::plugin() loads the first time
// one of them is wanted; a simulated session (pose-level camera, no window, no video) never
// loads it. The operator tool's image and video commands use it too, so `eyecontact study`, which
// forks a process per session, forks a small one. The types here carry cv::Mat (OpenCV's core,
// which both sides link).
//
// Where the plugin is looked for, first found wins:
//   1. $EYECONTACT_MEDIA_PLUGIN (a path to the file),
//   2. the installed place relative to the running executable (<bindir>/../<libdir>/eyecontact),
//   3. the build tree's (so tests and build/…/bin run without installing),
//   4. the configured install prefix's <libdir>/eyecontact.
//
// Threading: plugin() may be called from any thread (loads once); each reader, writer and window
// is used by one thread.

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace eyecontact::media {

// Video input: a subset of cv::VideoCapture.
class VideoReader {
 public:
  virtual ~VideoReader() = default;
  // A V4L2 device (a digit string is an index, else a /dev path), asked for MJPG at the given
  // size and rate with a one-frame buffer (the newest frame, not a queue of old ones).
  virtual bool open_device(const std::string& device, int width_px, int height_px,
                           double fps) = 0;
  // A network stream through FFmpeg, with open and read timeouts.
  virtual bool open_stream(const std::string& url, int timeout_ms) = 0;
  // A video file, or an image sequence (a printf pattern such as frames/%04d.png).
  virtual bool open_file(const std::string& path, bool sequence) = 0;
  virtual bool is_open() const = 0;
  virtual bool grab() = 0;
  virtual bool retrieve(cv::Mat& image) = 0;
  virtual void release() = 0;
  virtual int width_px() const = 0;
  virtual int height_px() const = 0;
  virtual double fps() const = 0;
  // What the last failed call said (OpenCV's exception text), or empty.
  virtual std::string last_error() const = 0;
};

// An MJPG .avi written by OpenCV's own encoder (no FFmpeg or GStreamer needed; works headless).
class VideoWriter {
 public:
  virtual ~VideoWriter() = default;
  virtual void write(const cv::Mat& bgr) = 0;
  virtual void release() = 0;  // finishes the file (playable after this)
};

// A named OpenCV window (highgui; Qt on Debian).
class Window {
 public:
  virtual ~Window() = default;
  virtual void show(const cv::Mat& image) = 0;  // and lets the toolkit draw; throws on failure
};

// The plugin's table of entry points. Every function catches OpenCV's exceptions itself except
// where it says it throws (cv::Exception, std::runtime_error).
struct Plugin {
  int abi = 0;  // kAbi of the plugin's build
  std::unique_ptr<VideoReader> (*new_reader)() = nullptr;
  // Null when the file cannot be opened.
  std::unique_ptr<VideoWriter> (*open_mjpeg)(const std::string& path, double fps, int width_px,
                                             int height_px) = nullptr;
  bool (*write_image)(const std::string& path, const cv::Mat& image) = nullptr;
  cv::Mat (*read_image)(const std::string& path) = nullptr;  // empty when unreadable
  // Whether a codec for the file's format is there (by its signature: cv::haveImageReader).
  bool (*can_read_image)(const std::string& path) = nullptr;
  // A borderless window at the origin with the frame's size, full screen; throws on failure.
  std::unique_ptr<Window> (*open_window)(const std::string& name, int width_px,
                                         int height_px) = nullptr;
};

// Bumped whenever Plugin or the classes above change: a plugin of another build is refused.
inline constexpr int kAbi = 1;
// The symbol the plugin exports: `const Plugin* eyecontact_media_plugin()`.
inline constexpr const char* kEntryPoint = "eyecontact_media_plugin";

// The process's plugin, loaded by the first call (from the places above); null when none could
// be loaded, and then `why` (when given) says what each place said. Later calls return the same.
const Plugin* plugin(std::string* why = nullptr);
// Whether plugin() has loaded it already (for tests and the start-up report; never loads).
bool loaded();
// The file plugin() loaded, or empty (never loads).
std::string loaded_path();

// Loads the plugin from one file, not cached (tests). Null and `why` on failure: the file is
// missing, not a shared object, lacks the entry point, or has another ABI.
const Plugin* load_from(const std::string& path, std::string* why);
// The places plugin() tries, in order.
std::vector<std::string> search_path();

}  // namespace eyecontact::media
