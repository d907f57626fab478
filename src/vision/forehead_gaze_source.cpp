#include "eyecontact/vision/forehead_gaze_source.hpp"

#include <pthread.h>

#include <stdexcept>

#include <fmt/format.h>

#include "eyecontact/core/logging.hpp"

namespace eyecontact::vision {

using namespace std::chrono_literals;

namespace {

// The FDM's camera must be another device than the person camera: one V4L2 device cannot be
// opened twice. Checked before anything is loaded.
const Config& checked(const Config& c) {
  const std::string& fdm = c.vision.fdm.device;
  if (fdm == "none")
    throw std::runtime_error("vision.fdm.device: none (the FDM is off; nothing to start)");
  if (c.vision.source == HeadInput::kCamera && capture_kind(fdm) == CaptureKind::kDevice &&
      fdm == c.vision.camera.device)
    throw std::runtime_error(fmt::format(
        "vision.fdm.device: '{}' is vision.camera.device too; the forehead camera must be a "
        "second camera (one V4L2 device cannot be opened twice)",
        fdm));
  return c;
}

}  // namespace

ForeheadGazeSource::ForeheadGazeSource(const Config& config, Clock& clock)
    : fdm_(checked(config), clock) {
  if (!fdm_.connect())
    throw std::runtime_error(fmt::format(
        "vision.fdm.device: cannot open the forehead camera '{}' (is it plugged in, and may "
        "this user read it? v4l2-ctl --list-devices lists the cameras)",
        fdm_.device()));
  logging::get("fdm")->info("FDM on the forehead camera {}", fdm_.device());
}

ForeheadGazeSource::~ForeheadGazeSource() { stop(); }

void ForeheadGazeSource::start(LatestBox<GazeObservation>& out) {
  if (thread_.joinable()) return;
  stop_.store(false, std::memory_order_relaxed);
  thread_ = std::thread([this, &out] { run(&out); });
  pthread_setname_np(thread_.native_handle(), "fdm");
}

void ForeheadGazeSource::stop() {
  stop_.store(true, std::memory_order_relaxed);
  if (thread_.joinable()) thread_.join();
}

bool ForeheadGazeSource::step(LatestBox<GazeObservation>& out, std::chrono::milliseconds timeout) {
  FdmObservation o;
  const bool got = fdm_.read(o, timeout);
  const CaptureStats& cs = fdm_.capture_stats();
  reconnects_.store(cs.reconnects, std::memory_order_relaxed);
  open_failures_.store(cs.open_failures, std::memory_order_relaxed);
  if (fdm_.finished()) finished_.store(true, std::memory_order_relaxed);
  if (!got) return false;
  GazeObservation g;
  g.stamp = o.stamp;
  g.crossing = o.looking;
  g.confidence = o.confidence;
  out.publish(g);
  frames_.fetch_add(1, std::memory_order_relaxed);
  looking_.store(o.looking, std::memory_order_relaxed);
  if (o.changed) {
    if (o.looking) crossings_.fetch_add(1, std::memory_order_relaxed);
    logging::get("fdm")->debug("{} (faces {}, sight yaw {:.1f}°, pitch {:.1f}°)",
                               o.looking ? "a face looks at the robot" : "no face looks any more",
                               o.faces, rad_to_deg(o.sight_yaw_rad),
                               rad_to_deg(o.sight_pitch_rad));
  }
  return true;
}

void ForeheadGazeSource::run(LatestBox<GazeObservation>* out) {
  const auto log = logging::get("fdm");
  while (!stop_.load(std::memory_order_relaxed)) {
    try {
      step(*out, 50ms);
    } catch (const std::exception& e) {
      // Nothing in the FDM is meant to throw after start-up (OpenCV on a corrupt frame might):
      // count, log the first and every 100th, go on with the next frame.
      const std::uint64_t n = failures_.fetch_add(1, std::memory_order_relaxed) + 1;
      if (n == 1 || n % 100 == 0) log->error("frame analysis failed ({} so far): {}", n, e.what());
    }
  }
}

ForeheadGazeSource::Stats ForeheadGazeSource::stats() const {
  Stats s;
  s.frames = frames_.load(std::memory_order_relaxed);
  s.crossings = crossings_.load(std::memory_order_relaxed);
  s.reconnects = reconnects_.load(std::memory_order_relaxed);
  s.open_failures = open_failures_.load(std::memory_order_relaxed);
  s.failures = failures_.load(std::memory_order_relaxed);
  s.looking = looking_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace eyecontact::vision
