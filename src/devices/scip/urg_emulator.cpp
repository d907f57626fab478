#include "eyecontact/devices/scip/urg_emulator.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/core/logging.hpp"
#include "eyecontact/devices/scip/urg04lx.hpp"

namespace eyecontact::scip {

namespace {

constexpr double kMmPerM = 1000.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Smallest positive t with origin + t·dir on the ellipse (given by its frame), or +inf.
double ray_ellipse(double dir_x, double dir_y, const EllipseFrame& f) {
  const double dx = f.c * dir_x - f.s * dir_y, dy = f.s * dir_x + f.c * dir_y;
  const double qa = dx * dx * f.ia2 + dy * dy * f.ib2;
  const double qb = 2.0 * (f.px * dx * f.ia2 + f.py * dy * f.ib2);
  const double disc = qb * qb - 4.0 * qa * f.qc;
  if (disc < 0.0 || qa <= 0.0) return kInf;
  const double r = std::sqrt(disc);
  const double t0 = (-qb - r) / (2.0 * qa), t1 = (-qb + r) / (2.0 * qa);
  if (t0 > 0.0) return t0;
  if (t1 > 0.0) return t1;
  return kInf;
}

double read_number(const YAML::Node& node, const char* key, double fallback,
                   const std::string& where) {
  const YAML::Node n = node[key];
  if (!n) return fallback;
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(where + ": '" + key + "' must be a number");
  }
}

}  // namespace

std::optional<SceneEllipse> parse_ellipse(std::string_view text, std::string* error) {
  std::array<double, 5> v{};
  std::size_t pos = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::size_t comma = text.find(',', pos);
    const std::string field(text.substr(pos, comma == std::string_view::npos ? text.npos
                                                                             : comma - pos));
    char* end = nullptr;
    v[i] = std::strtod(field.c_str(), &end);
    const bool last = i + 1 == v.size();
    if (field.empty() || end != field.c_str() + field.size() || !std::isfinite(v[i]) ||
        (last != (comma == std::string_view::npos))) {
      if (error) *error = "ellipse '" + std::string(text) + "': expected x_m,y_m,theta_deg,a_m,b_m";
      return std::nullopt;
    }
    pos = comma + 1;
  }
  if (v[3] <= 0.0 || v[4] <= 0.0) {
    if (error) *error = "ellipse '" + std::string(text) + "': semi-axes a_m, b_m must be > 0";
    return std::nullopt;
  }
  return SceneEllipse{v[0], v[1], deg_to_rad(v[2]), v[3], v[4]};
}

RoomSceneConfig load_scene_file(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  RoomSceneConfig c;
  if (const YAML::Node room = root["room"]) {
    c.width_m = read_number(room, "width_m", c.width_m, path + ": room");
    c.depth_m = read_number(room, "depth_m", c.depth_m, path + ": room");
    c.laser_to_back_wall_m =
        read_number(room, "laser_to_back_wall_m", c.laser_to_back_wall_m, path + ": room");
  }
  if (!(c.width_m > 0.0) || !(c.depth_m > c.laser_to_back_wall_m) ||
      !(c.laser_to_back_wall_m >= 0.0))
    throw std::runtime_error(path +
                             ": room: need width_m > 0 and depth_m > laser_to_back_wall_m >= 0");
  if (const YAML::Node list = root["ellipses"]) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = path + ": ellipses[" + std::to_string(i) + "]";
      SceneEllipse e;
      e.x_m = read_number(list[i], "x_m", e.x_m, where);
      e.y_m = read_number(list[i], "y_m", e.y_m, where);
      e.theta_rad = deg_to_rad(read_number(list[i], "theta_deg", 0.0, where));
      e.a_m = read_number(list[i], "a_m", e.a_m, where);
      e.b_m = read_number(list[i], "b_m", e.b_m, where);
      if (!(e.a_m > 0.0) || !(e.b_m > 0.0))
        throw std::runtime_error(where + ": a_m and b_m must be > 0");
      c.ellipses.push_back(e);
    }
  }
  return c;
}

EllipseFrame EllipseFrame::of(const SceneEllipse& e) {
  EllipseFrame f;
  f.c = std::cos(-e.theta_rad);
  f.s = std::sin(-e.theta_rad);
  // The ray origin (the laser) in the ellipse's own frame.
  f.px = f.c * (-e.x_m) - f.s * (-e.y_m);
  f.py = f.s * (-e.x_m) + f.c * (-e.y_m);
  f.ia2 = 1.0 / (e.a_m * e.a_m);
  f.ib2 = 1.0 / (e.b_m * e.b_m);
  f.qc = f.px * f.px * f.ia2 + f.py * f.py * f.ib2 - 1.0;
  return f;
}

RoomScene::RoomScene(RoomSceneConfig config)
    : config_(std::move(config)), noise_rng_(config_.noise_seed) {
  for (int step = 0; step < kUrg04lxStepCount; ++step) {
    const double a = urg04lx_step_to_rad(step);
    const auto s = static_cast<std::size_t>(step);
    step_dirs_[s] = {std::cos(a), std::sin(a)};
    walls_m_[s] = walls_m(step_dirs_[s].first, step_dirs_[s].second);
  }
  set_frames();
}

void RoomScene::set_ellipses(std::span<const SceneEllipse> ellipses) {
  config_.ellipses.assign(ellipses.begin(), ellipses.end());
  set_frames();
}

void RoomScene::set_frames() {
  const std::size_t n = config_.ellipses.size();
  frames_.resize(n);
  spans_.resize(n);
  constexpr double kStepRad = 2.0 * kPi / kUrg04lxStepsPerRev;
  for (std::size_t i = 0; i < n; ++i) {
    const SceneEllipse& e = config_.ellipses[i];
    frames_[i] = EllipseFrame::of(e);
    const double d = std::hypot(e.x_m, e.y_m), r = std::max(e.a_m, e.b_m);
    if (!(d > r * 1.0001)) {
      spans_[i] = {0, kUrg04lxMaxStep};
      continue;
    }
    const double centre = std::atan2(e.y_m, e.x_m), half = std::asin(r / d);
    const double lo = (centre - half) / kStepRad + kUrg04lxFrontStep - 1.0;
    const double hi = (centre + half) / kStepRad + kUrg04lxFrontStep + 1.0;
    // The steps cover −135°…+135° only: a span through the back (±180°) is clipped at both ends.
    spans_[i] = {static_cast<int>(std::clamp(std::floor(lo), 0.0, double{kUrg04lxMaxStep})),
                 static_cast<int>(std::clamp(std::ceil(hi), 0.0, double{kUrg04lxMaxStep}))};
    if (centre - half < -kPi || centre + half > kPi) spans_[i] = {0, kUrg04lxMaxStep};
  }
}

double RoomScene::range_m(double angle_rad) const {
  return ray_m(std::cos(angle_rad), std::sin(angle_rad));
}

double RoomScene::walls_m(double dx, double dy) const {
  const double x_min = -config_.laser_to_back_wall_m;
  const double x_max = config_.depth_m - config_.laser_to_back_wall_m;
  const double y_half = config_.width_m / 2.0;
  double best = kInf;
  if (dx > 0.0) best = std::min(best, x_max / dx);
  if (dx < 0.0) best = std::min(best, x_min / dx);
  if (dy > 0.0) best = std::min(best, y_half / dy);
  if (dy < 0.0) best = std::min(best, -y_half / dy);
  return best;
}

double RoomScene::ray_m(double dx, double dy) const {
  double best = walls_m(dx, dy);
  for (const EllipseFrame& f : frames_) best = std::min(best, ray_ellipse(dx, dy, f));
  return best;
}

std::uint16_t RoomScene::to_report_mm(double r_m) const {
  const double r_mm = r_m * kMmPerM;
  if (!(r_mm <= kUrg04lxDmaxMm)) return 0;  // beyond DMAX: code 0, "possibly at 22 m" (A8)
  if (r_mm < kUrg04lxDminMm) return kUrg04lxDminMm;
  return static_cast<std::uint16_t>(r_mm + 0.5);  // to the nearest mm (r_mm ≥ 20 here)
}

std::uint16_t RoomScene::step_range_mm(int step) const {
  return to_report_mm(range_m(urg04lx_step_to_rad(step)));
}

void RoomScene::fill(std::span<std::uint16_t> ranges_by_step, Nanos /*scan_start*/) {
  // The walls' ranges from the table, then each ellipse over the steps its span covers (the
  // same directions as range_m's, each ellipse's frame from set_ellipses()): the same ranges as
  // ray_m() per step, with a person's rays cast only where that person can be.
  ray_m_ = walls_m_;
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    const EllipseFrame& f = frames_[i];
    for (int step = spans_[i].first; step <= spans_[i].second; ++step) {
      const auto s = static_cast<std::size_t>(step);
      ray_m_[s] = std::min(ray_m_[s], ray_ellipse(step_dirs_[s].first, step_dirs_[s].second, f));
    }
  }
  const std::size_t n = std::min(ranges_by_step.size(), ray_m_.size());
  if (config_.range_noise_scale > 0.0) {
    // The draws first (one engine output gives two, in step order), then the arithmetic over
    // all steps at once: σ = scale × the datasheet accuracy, ±10 mm below 1 m, 1 % beyond.
    const NormalTable& table = NormalTable::get();
    const bool all_finite =
        std::all_of(ray_m_.begin(), ray_m_.begin() + static_cast<std::ptrdiff_t>(n),
                    [](double r) { return std::isfinite(r); });
    std::size_t s = 0;
    if (all_finite) {  // a closed room: every ray ends; the same draws, two at a time
      if (have_spare_ && s < n) {
        noise_[s++] = spare_;
        have_spare_ = false;
      }
      for (; s + 1 < n; s += 2) table.draw2(noise_rng_, noise_[s], noise_[s + 1]);
    }
    for (; s < n; ++s) {
      if (!std::isfinite(ray_m_[s])) {
        noise_[s] = 0.0F;
        continue;
      }
      if (!have_spare_) {
        table.draw2(noise_rng_, next_, spare_);
      } else {
        next_ = spare_;
      }
      have_spare_ = !have_spare_;
      noise_[s] = next_;
    }
    const double scale = config_.range_noise_scale;
    for (std::size_t k = 0; k < n; ++k) {
      const double r_m = ray_m_[k];
      const double accuracy_m = 0.010 * std::max(r_m, 1.0);
      ray_m_[k] = r_m + scale * accuracy_m * static_cast<double>(noise_[k]);
    }
  }
  for (std::size_t s = 0; s < n; ++s) ranges_by_step[s] = to_report_mm(ray_m_[s]);
  for (std::size_t s = n; s < ranges_by_step.size(); ++s)  // beyond the sensor's steps
    ranges_by_step[s] = to_report_mm(range_m(urg04lx_step_to_rad(static_cast<int>(s))));
}

// ----- UrgEmulator --------------------------------------------------------------------------

UrgEmulator::UrgEmulator(UrgEmulatorConfig config, RangeSource& scene, Clock& clock)
    : config_(std::move(config)), scene_(scene), clock_(clock), pty_(config_.link_path) {
  faults_ = config_.faults;
  boot(clock_.now());
}

UrgEmulator::~UrgEmulator() { stop(); }

void UrgEmulator::boot(Nanos now) {
  UrgModelConfig mc = config_.model;
  mc.boot_time = now;
  mc.seed = config_.model.seed + stats_.boots;  // a reboot does not replay the same faults
  if (stats_.boots > 0) mc.boot_timer_ms = 0;   // the timer starts from zero on power-up (A5)
  model_ = std::make_unique<UrgModel>(mc, scene_);
  model_->faults() = faults_;
  model_->faults().silent = silent_;
  ++stats_.boots;
}

void UrgEmulator::start() {
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this] { run(stop_); });
}

void UrgEmulator::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void UrgEmulator::unplug() {
  std::lock_guard lock(mutex_);
  if (!pty_.plugged()) return;
  pty_.unplug();
  ++stats_.unplugs;
  logging::get("laser")->info("emulator: unplugged {}", config_.link_path);
}

void UrgEmulator::replug() {
  std::lock_guard lock(mutex_);
  if (pty_.plugged()) return;
  pty_.replug();
  ++stats_.replugs;
  if (config_.power_cycle_on_replug) boot(clock_.now());
  logging::get("laser")->info("emulator: replugged {} ({})", config_.link_path,
                              pty_.slave_path());
}

void UrgEmulator::set_silent(bool silent) {
  std::lock_guard lock(mutex_);
  silent_ = silent;
  model_->faults().silent = silent;
}

void UrgEmulator::set_faults(const UrgFaults& faults) {
  std::lock_guard lock(mutex_);
  faults_ = faults;
  model_->faults() = faults;
  model_->faults().silent = silent_;
}

UrgEmulator::Stats UrgEmulator::stats() const {
  std::lock_guard lock(mutex_);
  Stats s = stats_;
  s.model = model_->stats();
  s.plugged = pty_.plugged();
  s.silent = silent_;
  s.time_adjust_mode = model_->time_adjust_mode();
  s.streaming = model_->streaming();
  return s;
}

std::string UrgEmulator::sent_bytes() const {
  std::lock_guard lock(mutex_);
  return sent_;
}

std::string UrgEmulator::slave_path() const {
  std::lock_guard lock(mutex_);
  return pty_.slave_path();
}

void UrgEmulator::step(Nanos now, std::span<const char> input) {
  std::lock_guard lock(mutex_);
  if (!input.empty()) {
    stats_.bytes_read += input.size();
    model_->receive(input, now);
  } else {
    model_->advance(now);
  }
  const std::string out = model_->take_output();
  if (out.empty()) return;
  // A host that stopped reading must not block the emulator: give up after a while and drop
  // the rest, as the sensor's own buffer would.
  const std::size_t n = pty_.write(out, std::chrono::milliseconds(200));
  stats_.bytes_written += n;
  if (config_.record_output) sent_.append(out.data(), n);
}

void UrgEmulator::run(const std::atomic<bool>& stop) {
  const Nanos t0 = clock_.now();
  const auto at = [&](double s) { return t0 + from_seconds(s); };
  bool silence_begun = false, silence_over = false, unplugged = false, replugged = false;
  Nanos unplug_time{0};
  std::array<char, 1024> buf{};
  while (!stop.load(std::memory_order_relaxed)) {
    const Nanos now = clock_.now();
    // Scheduled link faults (A10: silence, device-node removal).
    if (config_.silence_after_s >= 0.0 && !silence_begun && now >= at(config_.silence_after_s)) {
      silence_begun = true;
      set_silent(true);
      logging::get("laser")->info("emulator: silent for {} s", config_.silence_for_s);
    }
    if (silence_begun && !silence_over &&
        now >= at(config_.silence_after_s + config_.silence_for_s)) {
      silence_over = true;
      set_silent(false);
      logging::get("laser")->info("emulator: talking again");
    }
    if (config_.unplug_after_s >= 0.0 && !unplugged && now >= at(config_.unplug_after_s)) {
      unplugged = true;
      unplug_time = now;
      unplug();
    }
    if (unplugged && !replugged && config_.replug_after_s >= 0.0 &&
        now >= unplug_time + from_seconds(config_.replug_after_s)) {
      replugged = true;
      replug();
    }
    std::size_t n = 0;
    {
      // The pty is replaced by replug() under the mutex; read it under the mutex too, with a
      // short timeout, so the two never overlap.
      std::unique_lock lock(mutex_);
      if (pty_.plugged()) {
        n = pty_.read(buf, std::chrono::milliseconds(0));
      }
    }
    if (n == 0) {
      // Nothing waiting: sleep one poll period on the clock, then let due scans out.
      clock_.sleep_until(clock_.now() + config_.poll);
    }
    step(clock_.now(), std::span<const char>(buf.data(), n));
  }
}

}  // namespace eyecontact::scip
