#pragma once
// The daemon's thread structure (docs/architecture.md): five worker threads joined to the central loop
// by bounded lock-free hand-offs.
//
//   laser-capture ──scans(SPSC)──▶ particle-filter ──bodies(SPSC)──▶ srm ──situation(latest)──▶ loop
//                                        └──────────bodies(latest)──────────────────────────▶ loop
//   camera-capture ──heads(SPSC)──────────────────────────────────▶ srm
//        ├──────────────────────────────heads(latest)─────────────────────────────────────▶ loop
//        └──heads(latest)──▶ particle-filter  (the face's yaw tells the body's front from back)
//   loop ──ptu_commands(SPSC)──▶ ptu-driver ──ptu_state(latest)──▶ loop
//
// Each thread's work is a Stage: a deterministic step(now) that handles what input is available.
// Threaded, a Worker calls step() in a loop and sleeps on the stage's doorbell when idle; in
// lockstep simulation the loop calls step_all() once per tick in the same order on one thread.
// Components (LaserSource, BodyTracker, HeadSource, SituationRecognizer, PanTiltUnit) are plugged
// in by pointer; a stage without its component idles (the device is disabled, not faked).

#include <array>
#include <atomic>
#include <memory>
#include <string_view>
#include <thread>

#include "eyecontact/behaviour/situation_recognizer.hpp"
#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/doorbell.hpp"
#include "eyecontact/core/latest_box.hpp"
#include "eyecontact/core/observations.hpp"
#include "eyecontact/core/record_sink.hpp"
#include "eyecontact/core/spsc_queue.hpp"
#include "eyecontact/devices/laser_source.hpp"
#include "eyecontact/devices/pan_tilt.hpp"
#include "eyecontact/tracking/body_tracker.hpp"
#include "eyecontact/vision/head_source.hpp"

namespace eyecontact {

// All hand-offs, sized once from the config.
struct Channels {
  explicit Channels(const QueueConfig& q);

  SpscQueue<LaserScan> scans;              // laser-capture -> particle-filter
  SpscQueue<BodySet> bodies_to_srm;        // particle-filter -> srm
  LatestBox<BodySet> bodies;               // particle-filter -> loop
  SpscQueue<HeadObservation> heads_to_srm; // camera-capture -> srm
  LatestBox<HeadObservation> heads;        // camera-capture -> loop
  LatestBox<HeadObservation> heads_to_body;  // camera-capture -> particle-filter (front/back)
  LatestBox<SituationEstimate> situation;  // srm -> loop
  SpscQueue<PtuCommand> ptu_commands;      // loop -> ptu-driver
  LatestBox<PtuState> ptu_state;           // ptu-driver -> loop
  LatestBox<GazeObservation> gaze;         // camera-capture (FDM) or the simulator -> loop
  // What the robot's outputs did, for the people around it (a simulated lab's participant):
  LatestBox<SpeechHeard> speech_heard;     // speaker (lockstep: the loop) -> the simulator
  LatestBox<EyesShown> eyes_shown;         // eye display (lockstep: the loop) -> the simulator
  // The operator console's view of the laser (console_feed.hpp): the newest scan, published by
  // laser-capture only when a console runs (set before the threads start).
  LatestBox<LaserScan> scans_to_console;   // laser-capture -> console
  bool console_scans = false;
  // The ROS 2 bridge's view of the laser (ros2/bridge.hpp): every scan, when the bridge runs (set
  // before the threads start; the queue and the doorbell are the bridge's).
  SpscQueue<LaserScan>* scans_to_ros2 = nullptr;  // laser-capture -> ros2-bridge
  Doorbell* ros2_bell = nullptr;

  Doorbell particle_filter_bell;  // rung when a scan is queued
  Doorbell srm_bell;              // rung when bodies or heads are queued
  Doorbell ptu_bell;              // rung when a PTU command is queued
  Doorbell idle_bell;             // for stages without input queues (sources); rung on stop
  // Lockstep: no stage thread sleeps on the bells, so ringing them is no system call.
  void silence_bells(bool on);
  // Every hand-off's sides to the threads that use them next (start_threads after lockstep steps).
  void release_sides();
};

class Stage {
 public:
  virtual ~Stage() = default;
  virtual std::string_view name() const = 0;
  // Handles the input available now (a source may wait up to a short timeout for its device).
  // Returns the number of items handled; 0 means "idle", and the worker sleeps on bell().
  virtual std::size_t step(Nanos now) = 0;
  virtual Doorbell& bell() = 0;
};

// Runs one Stage on its own named thread. Exceptions from a step are logged (throttled),
// counted and survived: the worker backs off and steps again.
class Worker {
 public:
  Worker(Stage& stage, const Clock& clock);
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;
  void start();
  void request_stop();
  void join();
  std::uint64_t steps() const { return steps_.load(std::memory_order_relaxed); }
  std::uint64_t items() const { return items_.load(std::memory_order_relaxed); }
  std::uint64_t failures() const { return failures_.load(std::memory_order_relaxed); }

 private:
  void run();
  Stage& stage_;
  const Clock& clock_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> steps_{0}, items_{0}, failures_{0};
};

// The components a pipeline runs with; null = not configured (that thread idles).
struct Components {
  LaserSource* laser = nullptr;
  BodyTracker* body_tracker = nullptr;
  HeadSource* head = nullptr;
  SituationRecognizer* srm = nullptr;
  PanTiltUnit* ptu = nullptr;
};

class Pipeline {
 public:
  // `records` (optional) receives the records the stages write (`body` from the particle
  // filter), stamped relative to `origin` on the session clock.
  // `frame`: the loop period, the SRM's debounce frame.
  Pipeline(const QueueConfig& queues, Components components, const Clock& clock,
           RecordSink* records = nullptr, Nanos origin = Nanos{0},
           Nanos frame = std::chrono::nanoseconds(33'333'333));
  ~Pipeline();

  Channels& channels() { return channels_; }

  void start_threads();  // threaded mode
  void stop_threads();   // rings every bell, joins; idempotent
  bool threaded() const { return threaded_; }
  // Lockstep mode: every stage once, in data-flow order, on the calling thread. Nobody sleeps
  // on a bell then: the bells are silenced (no eventfd write per ring) until start_threads().
  void step_all(Nanos now);
  // The session's last command: the head goes home. Threaded, the PTU thread is woken and given
  // up to 200 ms (on `steady`) to send it; in lockstep one more step at `now` sends it.
  void send_home(Nanos now, Clock& steady);

  static constexpr std::size_t kStages = 5;
  std::array<Stage*, kStages> stages();
  const Worker* worker(std::size_t i) const { return workers_[i].get(); }

 private:
  Channels channels_;
  Components components_;
  const Clock& clock_;
  std::array<std::unique_ptr<Stage>, kStages> stages_;
  std::array<std::unique_ptr<Worker>, kStages> workers_;
  bool threaded_ = false;
  bool silenced_ = false;  // lockstep: the bells silenced (step_all)
  // How long a source stage waits for its device: 50 ms threaded, 0 (poll) in lockstep.
  std::chrono::milliseconds source_wait_{0};
};

}  // namespace eyecontact
