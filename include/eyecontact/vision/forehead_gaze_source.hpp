#pragma once
// FDM on the robot (issue 5): the forehead camera (vision.fdm.device) runs ForeheadFdm on its own
// thread ("fdm") and publishes one GazeObservation per frame into the pipeline's gaze box
// (Channels::gaze, read by the loop): crossing = the debounced "a face looks at me"
// (vision.fdm.on_frames / off_frames), confidence = that of this frame's most frontal face (0
// when it has none, also while the debounced crossing is still on),
// stamp = the frame's capture time on the given clock (the session clock on the robot).
//
// Start-up refuses what cannot work: a missing or unloadable model (ModelError) and a camera that
// cannot be opened, or the person camera's own V4L2 device (std::runtime_error naming
// vision.fdm.device). Afterwards nothing throws: a camera that vanishes is reopened every
// vision.camera.reconnect_interval_s (counted in stats().reconnects; the verdict restarts from
// "not looking"), and no observation is published meanwhile, so the loop's freshness rule
// (a gaze older than 0.5 s is not "now") turns the crossing off. A file or image sequence plays
// once at vision.camera.fps (tests, replays).
//
// Threading: the constructor, start() and stop() on one thread (Devices'); step() on the fdm
// thread once started (or, without start(), on the caller's: tests); stats() from any thread.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/latest_box.hpp"
#include "eyecontact/core/observations.hpp"
#include "eyecontact/vision/camera_sources.hpp"

namespace eyecontact::vision {

class ForeheadGazeSource {
 public:
  struct Stats {
    std::uint64_t frames = 0;           // frames analysed = observations published
    std::uint64_t crossings = 0;        // times the debounced verdict turned on
    std::uint64_t reconnects = 0;       // camera reopened after a loss
    std::uint64_t open_failures = 0;    // attempts to open the camera that failed
    std::uint64_t failures = 0;         // frames whose analysis threw (logged, survived)
    bool looking = false;               // the last verdict
  };

  // Loads the models and opens the camera; throws as described above.
  ForeheadGazeSource(const Config& config, Clock& clock);
  ~ForeheadGazeSource();  // stop()
  ForeheadGazeSource(const ForeheadGazeSource&) = delete;
  ForeheadGazeSource& operator=(const ForeheadGazeSource&) = delete;

  // Starts the fdm thread publishing into `out` (one writer: nothing else may publish there).
  // Once; a second call is ignored.
  void start(LatestBox<GazeObservation>& out);
  // Stops and joins the thread (≤ 50 ms plus one frame); idempotent. `out` is not touched after.
  void stop();
  bool running() const { return thread_.joinable(); }

  // One frame: waits up to `timeout` for it, publishes its observation to `out`. False when no
  // frame came. The thread's body; tests drive it directly.
  bool step(LatestBox<GazeObservation>& out, std::chrono::milliseconds timeout);

  Stats stats() const;
  const std::string& device() const { return fdm_.device(); }
  // The models its detector loaded (keys under vision.models).
  const std::vector<std::string>& models() const { return fdm_.models(); }
  // The forehead camera's health (written by the fdm thread, read by the loop).
  const DeviceHealth& health() const { return fdm_.health(); }
  bool finished() const { return finished_.load(std::memory_order_relaxed); }

 private:
  void run(LatestBox<GazeObservation>* out);

  ForeheadFdm fdm_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
  std::atomic<std::uint64_t> frames_{0}, crossings_{0}, reconnects_{0}, open_failures_{0},
      failures_{0};
  std::atomic<bool> looking_{false};
};

}  // namespace eyecontact::vision
