#pragma once
// EyeDisplay: the EBM's imperative shell. Its own thread renders the eyes at a fixed rate from
// the latest EyeCommand, shows them in a full-screen OpenCV window on the projector's X display
// (only when one is configured and reachable; headless is normal), optionally records every
// frame slot to an MJPG .avi (works headless) and saves PNG frames on request. Window, video and
// PNG go through the media plugin (include/eyecontact/media/media.hpp), loaded only when one of
// them is wanted: headless, unrecorded eyes (a simulated session's) never load it.
//
// Threading contract: ONE producer thread calls command() (the 30 Hz loop): a LatestBox publish,
// wait-free, never allocates; the newest command wins (commands carry the whole state). stats()
// from any thread. request_png() from any thread except the tick (it takes a mutex and copies a
// string). start()/stop() at start-up and shutdown. Without start(), step() renders one frame on
// the caller's thread (lockstep simulation, tools, tests).
//
// Timing: frame k is rendered for the slot time t0 + k/fps (absolute deadlines). A frame that
// cannot start within its slot is dropped and counted; the video then repeats the last frame
// for the skipped slots, so the recording's timeline stays the session clock's (frame k of
// eyes.avi shows slot t0 + k/fps, t0 = stats().first_frame).

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <opencv2/core.hpp>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/latest_box.hpp"
#include "eyecontact/core/observations.hpp"
#include "eyecontact/output/eye_animator.hpp"
#include "eyecontact/output/eye_renderer.hpp"

namespace eyecontact::media {
class VideoWriter;
class Window;
}  // namespace eyecontact::media

namespace eyecontact::output {

struct EyeDisplayParams {
  EyeRendererParams renderer;          // size, mirror, eye-turn limit
  BlinkParams blink;                   // rate and default duration of a BLINK
  double fps = 30.0;                   // config output.eyes.fps
  std::string display = "none";        // config output.eyes.display: ":0", or none
  std::string video_path;              // empty = no recording; e.g. <session>/eyes.avi
  std::string window_name = "eyecontact eyes";
  // Where each rendered frame's eyelid closure is reported (the eyes as shown). Null: nowhere.
  LatestBox<EyesShown>* shown = nullptr;
};

struct EyeDisplayStats {
  std::uint64_t frames_rendered = 0;
  std::uint64_t frames_dropped = 0;    // slots skipped because the thread was late
  std::uint64_t video_frames = 0;      // frames written to the video (dropped slots repeated)
  std::uint64_t frames_shown = 0;      // frames shown in the window
  std::uint64_t commands = 0;          // commands taken from the box
  std::uint64_t commands_overwritten = 0;  // published but replaced before the thread saw them
  std::uint64_t blinks = 0;            // BLINK actions started
  std::uint64_t pngs_saved = 0;
  std::uint64_t png_failures = 0;
  bool window_open = false;
  bool video_open = false;
  bool blinking = false;
  double last_render_ms = 0.0;         // render cost of the last frame (EyeRenderer only)
  double max_render_ms = 0.0;
  Nanos first_frame{};                 // slot time of frame 0 (video frame 0)
};

class EyeDisplay {
 public:
  EyeDisplay(EyeDisplayParams params, Clock& clock);
  ~EyeDisplay();  // stop()
  EyeDisplay(const EyeDisplay&) = delete;
  EyeDisplay& operator=(const EyeDisplay&) = delete;

  // Opens the video file and (when the display is reachable) sets DISPLAY for the window, then
  // starts the render thread. Call during start-up, before other threads read the environment.
  // Failures to open the window or the video are warnings, never fatal.
  void start();
  // Stops the thread, closes the window and finishes the video file (playable after this).
  void stop();

  // Producer side (the loop): never blocks, never allocates.
  void command(const EyeCommand& c) { box_.publish(c); }
  // Saves the next rendered frame as a PNG at path (folders must exist).
  void request_png(const std::string& path);

  EyeDisplayStats stats() const;

  // Without start(): renders the frame for time `now` on the caller's thread (takes the newest
  // command first, writes the video and a requested PNG like the thread does). The Mat stays
  // valid until the next step().
  const cv::Mat& step(Nanos now);

  // Whether an X display is reachable (local :N through its socket, host:N over TCP), and why
  // not. "none" is never available.
  static bool display_available(const std::string& display, std::string* why = nullptr);

 private:
  void run();
  void render_slot(Nanos slot);
  void open_window();
  void show_window();
  void close_window();
  void open_video();
  void close_video();

  EyeDisplayParams params_;
  Clock& clock_;
  EyeRenderer renderer_;
  EyeAnimator animator_;              // render side only
  LatestBox<EyeCommand> box_;
  cv::Mat frame_;                     // render side only
  std::unique_ptr<media::VideoWriter> video_;  // media plugin (include/eyecontact/media)
  std::unique_ptr<media::Window> window_;
  bool video_tried_ = false;
  bool use_window_ = false;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  bool have_first_ = false;

  std::mutex png_mutex_;
  std::string png_request_;           // guarded by png_mutex_

  std::atomic<std::uint64_t> frames_rendered_{0}, frames_dropped_{0}, video_frames_{0}, frames_shown_{0},
      commands_{0}, blinks_{0}, pngs_saved_{0}, png_failures_{0};
  std::atomic<bool> window_flag_{false}, video_flag_{false}, blinking_flag_{false};
  std::atomic<std::int64_t> last_render_ns_{0}, max_render_ns_{0}, first_frame_ns_{0};
};

}  // namespace eyecontact::output
