#pragma once
// UrgEmulator: the threaded shell around UrgModel (docs/protocols.md A10). It owns a PtyDevice (the
// emulated serial line, published as a symlink) and moves bytes between it and the model on a
// real-time Clock, adding the link-level faults the model cannot express: the device node
// disappearing (unplug, Part C #10) and coming back, and a sensor that goes silent.
//
// Threading: start()/stop() or run(stop_flag) from one owner thread; the fault controls and
// stats() may be called from any thread (they take the emulator's mutex).
//
// RoomScene: what the emulated laser sees — the walls of a rectangular room and ellipses
// (person bodies), ray-cast per step with angle(step) = (step − 384)·2π/1024, CCW from the
// laser's x axis (A8).

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/random.hpp"
#include "eyecontact/devices/scip/urg04lx.hpp"
#include "eyecontact/devices/scip/urg_model.hpp"
#include "eyecontact/devices/serial/pty.hpp"

namespace eyecontact::scip {

struct SceneEllipse {
  double x_m = 0.0, y_m = 0.0;  // centre in the laser frame (x ahead, y left)
  double theta_rad = 0.0;       // orientation of the a axis, CCW from x
  double a_m = 0.25, b_m = 0.15;  // semi-axes (a typical body: shoulders × chest)
};

struct RoomSceneConfig {
  double width_m = 5.0;   // side wall to side wall (y), the laser on the centre line
  double depth_m = 4.0;   // back wall to front wall (x)
  double laser_to_back_wall_m = 0.3;  // the laser stands this far in front of the back wall
  std::vector<SceneEllipse> ellipses;
  // Range noise of fill(): Gaussian (core/random.hpp: tails cut at 3.7σ), σ = range_noise_scale
  // × the datasheet accuracy (±10 mm up to 1 m, ±1 % of the distance beyond), then quantised to
  // whole mm as the sensor reports.
  // 0.5 reads the datasheet's ± as a 2σ bound; 0 gives exact ranges (step_range_mm()).
  double range_noise_scale = 0.0;
  std::uint64_t noise_seed = 1;
};

// Parses "x,y,theta_deg,a,b" (the --ellipse flag). nullopt with `error` set on bad text.
std::optional<SceneEllipse> parse_ellipse(std::string_view text, std::string* error = nullptr);
// Loads a YAML scene: room: {width_m, depth_m, laser_to_back_wall_m}, ellipses: [{x_m, y_m,
// theta_deg, a_m, b_m}, ...]. Throws std::runtime_error with file and key on bad input.
RoomSceneConfig load_scene_file(const std::string& path);

// An ellipse as a ray meets it: the rotation into its own frame, the laser's position there and
// its inverse squared semi-axes (made once per ellipse, not once per ray).
struct EllipseFrame {
  double c = 1.0, s = 0.0;    // cos and sin of −θ
  double px = 0.0, py = 0.0;  // the laser in the ellipse's frame
  double ia2 = 1.0, ib2 = 1.0;
  double qc = 0.0;            // px²/a² + py²/b² − 1
  static EllipseFrame of(const SceneEllipse& e);
};

class RoomScene final : public RangeSource {
 public:
  explicit RoomScene(RoomSceneConfig config);
  // One revolution: every step's range with the configured noise.
  void fill(std::span<std::uint16_t> ranges_by_step, Nanos scan_start) override;
  // Moves the people (a scripted scene, the virtual participant). Not thread-safe: call it from
  // the thread that drives fill().
  void set_ellipses(std::span<const SceneEllipse> ellipses);
  // Range of one ray in the laser frame, metres (+inf when nothing is hit).
  double range_m(double angle_rad) const;
  // What the sensor reports for a step: mm, or error code 0 beyond DMAX (A8: "possibly 22 m").
  std::uint16_t step_range_mm(int step) const;
  const RoomSceneConfig& config() const { return config_; }

 private:
  std::uint16_t to_report_mm(double r_m) const;
  double ray_m(double dir_x, double dir_y) const;  // range_m along a unit direction
  double walls_m(double dir_x, double dir_y) const;  // the room's walls alone
  void set_frames();  // frames_ and spans_ from config_.ellipses

  RoomSceneConfig config_;
  std::vector<EllipseFrame> frames_;  // config_.ellipses as rays meet them
  // The steps each ellipse can meet (from its bounding circle, a step's margin either side):
  // fill() casts only those rays against it. All steps when the laser is inside the circle.
  std::vector<std::pair<int, int>> spans_;
  std::array<std::pair<double, double>, kUrg04lxStepCount> step_dirs_{};  // cos, sin per step
  std::array<double, kUrg04lxStepCount> walls_m_{};  // the walls' range per step (they stay put)
  std::array<double, kUrg04lxStepCount> ray_m_{};    // fill()'s rays
  std::array<float, kUrg04lxStepCount> noise_{};     // fill()'s draws, in σ
  Xoshiro256 noise_rng_;  // range noise: two draws of the normal table per engine output
  float next_ = 0.0F, spare_ = 0.0F;
  bool have_spare_ = false;
};

struct UrgEmulatorConfig {
  std::string link_path;
  UrgModelConfig model;  // boot_time is set to the clock's now() at start-up
  UrgFaults faults;
  // Link faults, seconds after start(); negative = off.
  double silence_after_s = -1.0, silence_for_s = 0.0;
  double unplug_after_s = -1.0, replug_after_s = -1.0;  // replug: seconds after the unplug
  // A USB-powered URG-04LX reboots when replugged: SCIP 1.1 again, timer from zero (A5).
  bool power_cycle_on_replug = true;
  bool record_output = false;  // keep every byte written to the pty (tests compare captures)
  std::chrono::milliseconds poll{2};  // the loop's read timeout: bounds the added latency
};

class UrgEmulator {
 public:
  struct Stats {
    UrgModel::Stats model;
    std::uint64_t bytes_written = 0;
    std::uint64_t bytes_read = 0;
    std::uint64_t unplugs = 0, replugs = 0;
    std::uint64_t boots = 0;
    bool plugged = true;
    bool silent = false;
    bool time_adjust_mode = false;  // the model's state, for tests to wait on
    bool streaming = false;
  };

  // Creates the pty and its symlink at once (throws when that is impossible: refusing to start).
  UrgEmulator(UrgEmulatorConfig config, RangeSource& scene, Clock& clock);
  ~UrgEmulator();
  UrgEmulator(const UrgEmulator&) = delete;
  UrgEmulator& operator=(const UrgEmulator&) = delete;

  void start();  // a thread running run()
  void stop();
  // The loop: until `stop` is true. Times for the scheduled faults count from the first call.
  void run(const std::atomic<bool>& stop);

  // Fault controls (any thread).
  void unplug();
  void replug();
  void set_silent(bool silent);
  void set_faults(const UrgFaults& faults);

  Stats stats() const;
  std::string sent_bytes() const;  // with record_output
  const std::string& link_path() const { return config_.link_path; }
  std::string slave_path() const;

 private:
  void boot(Nanos now);
  void step(Nanos now, std::span<const char> input);

  UrgEmulatorConfig config_;
  RangeSource& scene_;
  Clock& clock_;
  mutable std::mutex mutex_;
  serial::PtyDevice pty_;
  std::unique_ptr<UrgModel> model_;
  UrgFaults faults_;
  bool silent_ = false;
  Stats stats_;
  std::string sent_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace eyecontact::scip
