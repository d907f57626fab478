#pragma once
// The simulated lab around the daemon in `--sim`: the virtual participant stepped at the camera
// rate on the camera-capture thread, as the daemon's HeadSource. Each frame it perceives what
// the robot's devices did (sim/perception.hpp: the PTU's own position and velocity, the
// speaker's audio, the eye display's frames — never the behaviour's intentions), steps the
// participant, moves their body in the URG emulator's
// scene (so the laser driver parses real SCIP frames of them), returns the head tracker's view of
// their head (≈ 3° error, lost beyond ±90°; encoded as an ECHEAD datagram and parsed by the UDP
// input's receiver, the path of an external tracker) and publishes the FDM's verdict (Channels::gaze).
// `truth` records (10 Hz) keep the participant's real pose and gaze for later comparison.

#include <array>
#include <functional>
#include <memory>
#include <mutex>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/config.hpp"
#include "eyecontact/core/latest_box.hpp"
#include "eyecontact/core/record_sink.hpp"
#include "eyecontact/devices/scip/urg_emulator.hpp"
#include "eyecontact/sim/participant.hpp"
#include "eyecontact/sim/perception.hpp"
#include "eyecontact/sim/room.hpp"
#include "eyecontact/sim/sensors.hpp"
#include "eyecontact/vision/head_datagram.hpp"
#include "eyecontact/vision/head_source.hpp"

namespace eyecontact {

// The emulator's scene behind a mutex: the emulator thread casts rays, the simulator moves people.
class SharedScene final : public scip::RangeSource {
 public:
  explicit SharedScene(scip::RoomSceneConfig c) : scene_(std::move(c)) {}
  void fill(std::span<std::uint16_t> ranges_by_step, Nanos scan_start) override {
    std::lock_guard<std::mutex> lock(mutex_);
    scene_.fill(ranges_by_step, scan_start);
  }
  void set_ellipses(std::span<const scip::SceneEllipse> e) {
    std::lock_guard<std::mutex> lock(mutex_);
    scene_.set_ellipses(e);
  }

 private:
  std::mutex mutex_;
  scip::RoomScene scene_;
};

// The PTU as the participant sees it move: its pan from pan zero and pan velocity at `now`, read
// from the unit itself (the emulator's or the in-process model's state, not the driver's view).
struct PanReading {
  double pan_rad = 0.0;
  double velocity_rad_s = 0.0;
};
using PtuView = std::function<PanReading(Nanos now)>;

namespace sim {
class RenderedCameras;
}

class SimWorld final : public HeadSource {
 public:
  // With sim.camera rendered, loads the vision models and a portrait (vision::ModelError,
  // std::runtime_error).
  SimWorld(const Config& config, SharedScene& scene, Clock& clock);
  ~SimWorld() override;
  // The lab's PTU (before the threads start); without one the head stays at pan zero.
  void watch_ptu(PtuView view) { ptu_view_ = std::move(view); }
  // Before the threads start: what the speaker and the eye display report, where to publish
  // the FDM's verdict, and where the truth records go (session time from `origin`).
  void attach(LatestBox<SpeechHeard>& speech, LatestBox<EyesShown>& eyes,
              LatestBox<GazeObservation>& gaze, RecordSink* records, Nanos origin);

  // One camera frame: waits for its time, steps the world, returns the head observation. A
  // camera does not queue frames its reader has no time for: when this thread is a frame or more
  // behind the clock (the rendered camera's renders and vision slower than 30 Hz), the world
  // steps through the missed frames without the cameras (the participant, the laser scene and
  // the truth records keep their rate) and only the newest is seen. Never in lockstep, where
  // the clock waits for the thread.
  bool read(HeadObservation& out, std::chrono::milliseconds timeout) override;

  const sim::ParticipantState& truth() const { return participant_.state(); }
  // Frames the cameras did not see because the thread was behind (read()).
  std::uint64_t dropped_frames() const { return dropped_frames_; }

 private:
  // The world at `stamp`; with `out`, the cameras' view of it too.
  void step(Nanos stamp, HeadObservation* out);
  sim::SimRoom room_;
  sim::VirtualParticipant participant_;
  sim::HeadSensor head_sensor_;
  sim::FdmModel fdm_;
  std::unique_ptr<sim::RenderedCameras> rendered_;  // sim.camera: rendered
  // The head tracker's view reaches the daemon as an external tracker's does: as ECHEAD
  // datagrams through the receiver UdpHeadSource uses (in-process, so fast mode stays
  // deterministic).
  vision::HeadDatagramReceiver head_input_;
  std::uint32_t head_seq_ = 0;
  sim::LaserSceneParams scene_params_;
  SharedScene& scene_;
  Clock& clock_;
  Nanos frame_;
  Nanos next_frame_{0};
  bool started_ = false;
  PtuView ptu_view_;
  LatestBox<SpeechHeard>* speech_ = nullptr;
  LatestBox<EyesShown>* eyes_ = nullptr;
  LatestBox<GazeObservation>* gaze_ = nullptr;
  RecordSink* records_ = nullptr;
  Nanos origin_{0};
  SpeechHeard heard_;
  EyesShown shown_;
  sim::RobotPerception perception_;
  std::array<scip::SceneEllipse, 2> people_{};
  int frames_ = 0;
  std::uint64_t dropped_frames_ = 0;
};

}  // namespace eyecontact
