#include "eyecontact/devices/ptu/emulator.hpp"

#include <array>

#include "eyecontact/core/logging.hpp"

namespace eyecontact::ptu {
namespace {

// How long the thread waits for host bytes per turn: the model's output (motion ends, `A`,
// `!T!T!P!P*`) is at most this late. 2 ms is far below one byte time at 9600 baud (~1 ms/byte).
constexpr std::chrono::milliseconds kTurn{2};

}  // namespace

PtuEmulator::PtuEmulator(PtuEmulatorOptions options, Clock& clock)
    : options_(std::move(options)),
      clock_(clock),
      start_(clock.now()),
      pty_(options_.link_path),
      model_(options_.params, options_.faults, Nanos{0}),
      slave_path_(pty_.slave_path()) {
  thread_ = std::thread([this] { run(); });
}

PtuEmulator::~PtuEmulator() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  pty_.unplug();  // removes the symlink
}

std::string PtuEmulator::slave_path() const {
  std::lock_guard lock(mutex_);
  return slave_path_;
}

void PtuEmulator::unplug() { plug_request_ = -1; }
void PtuEmulator::replug() { plug_request_ = +1; }

void PtuEmulator::set_silent(bool silent) {
  std::lock_guard lock(mutex_);
  model_.faults().silent = silent;
}

void PtuEmulator::with_faults(const std::function<void(Faults&)>& change) {
  std::lock_guard lock(mutex_);
  change(model_.faults());
}

void PtuEmulator::power_cycle(Params params) {
  std::lock_guard lock(mutex_);
  const Faults faults = model_.faults();
  model_ = PtuModel(std::move(params), faults, elapsed());
}

ModelStats PtuEmulator::model_stats() const {
  std::lock_guard lock(mutex_);
  return model_.stats();
}

double PtuEmulator::position_pos(Axis axis) const {
  std::lock_guard lock(mutex_);
  return model_.position_pos(axis);
}

void PtuEmulator::state_now(Axis axis, double& position_pos, double& velocity_pos_s) {
  std::lock_guard lock(mutex_);
  model_.advance(elapsed());
  position_pos = model_.position_pos(axis);
  velocity_pos_s = model_.velocity_pos_s(axis);
}

bool PtuEmulator::moving(Axis axis) const {
  std::lock_guard lock(mutex_);
  return model_.moving(axis);
}

std::string PtuEmulator::received() const {
  std::lock_guard lock(mutex_);
  return received_;
}

void PtuEmulator::run() {
  auto log = logging::get("ptu");
  std::array<char, 512> buf{};
  bool scheduled_unplug_done = false;
  bool scheduled_replug_done = false;
  bool silence_started = false;
  bool silence_ended = false;
  Nanos unplugged_at{0};
  while (!stop_) {
    const Nanos now = elapsed();
    // Scheduled link faults (docs/protocols.md B9 faults; the unplug is a pulled USB adapter).
    if (options_.unplug_after && !scheduled_unplug_done && now >= *options_.unplug_after) {
      scheduled_unplug_done = true;
      plug_request_ = -1;
    }
    if (scheduled_unplug_done && !scheduled_replug_done && !pty_.plugged() &&
        now >= unplugged_at + options_.replug_after) {
      scheduled_replug_done = true;
      plug_request_ = +1;
    }
    if (options_.silence_after && !silence_started && now >= *options_.silence_after) {
      silence_started = true;
      set_silent(true);
      log->info("emulator: silent for {:.1f} s", to_seconds(options_.silence_for));
    }
    if (silence_started && !silence_ended &&
        now >= *options_.silence_after + options_.silence_for) {
      silence_ended = true;
      set_silent(false);
      log->info("emulator: talking again");
    }
    const int request = plug_request_.exchange(0);
    if (request < 0 && pty_.plugged()) {
      pty_.unplug();
      unplugged_at = now;
      plugged_ = false;
      ++unplugs_;
      log->info("emulator: unplugged {}", options_.link_path);
    } else if (request > 0 && !pty_.plugged()) {
      try {
        pty_.replug();
        plugged_ = true;
        std::lock_guard lock(mutex_);
        slave_path_ = pty_.slave_path();
        log->info("emulator: plugged {} -> {}", options_.link_path, slave_path_);
      } catch (const std::exception& e) {
        log->error("emulator: cannot replug {}: {}", options_.link_path, e.what());
      }
    }

    const std::size_t n = pty_.read(buf, kTurn);
    std::string out;
    {
      std::lock_guard lock(mutex_);
      const Nanos t = elapsed();
      if (n > 0) {
        const std::string_view bytes(buf.data(), n);
        if (options_.record_input) received_.append(bytes);
        model_.receive(bytes, t);
      } else {
        model_.advance(t);
      }
      out = model_.take_output();
    }
    // Dropped while unplugged (a missing cable) or when nobody reads the slave for 50 ms: a
    // host that went away must never block the emulator thread.
    if (!out.empty()) pty_.write(out, std::chrono::milliseconds(50));
  }
}

}  // namespace eyecontact::ptu
