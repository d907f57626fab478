#include "eyecontact/console/replay.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <span>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "eyecontact/core/geometry.hpp"
#include "eyecontact/devices/device_health.hpp"
#include "eyecontact/devices/scip/reply_parser.hpp"

namespace eyecontact::console {

namespace {

using nlohmann::json;

// Records that happen many times a second: the state carries them, the timeline does not.
bool replay_frequent(std::string_view type) {
  return type == "body" || type == "ptu" || type == "head" || type == "truth" ||
         type == "loop_stats";
}

double number_or(const json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}
double rad_or_zero(const json& j, const char* key) {
  return deg_to_rad(number_or(j, key, 0.0));
}
std::string text_or(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}
bool bool_or(const json& j, const char* key, bool fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_boolean() ? it->get<bool>() : fallback;
}
std::uint64_t count_or(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number_unsigned() ? it->get<std::uint64_t>() : 0;
}

std::size_t device_index(std::string_view d) {
  if (d == "laser") return 0;
  if (d == "ptu") return 1;
  if (d == "camera") return 2;
  if (d == "fdm") return 3;
  return 4;
}

std::uint8_t fault_code(std::string_view what) {
  for (std::uint8_t i = 0; i <= static_cast<std::uint8_t>(DeviceFault::kBusy); ++i)
    if (to_string(static_cast<DeviceFault>(i)) == what) return i;
  return 0;
}

}  // namespace

ReplayTimeline ReplayTimeline::parse(std::string_view jsonl) {
  ReplayTimeline tl;
  std::size_t pos = 0;
  while (pos < jsonl.size()) {
    std::size_t end = jsonl.find('\n', pos);
    const bool torn = end == std::string_view::npos;  // the last line of a killed session
    if (torn) end = jsonl.size();
    const std::string_view line = jsonl.substr(pos, end - pos);
    pos = end + 1;
    if (line.empty()) continue;
    json j = json::parse(line.begin(), line.end(), nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object() || !j.contains("t") || !j["t"].is_number() ||
        !j.contains("type") || !j["type"].is_string() || !std::isfinite(j["t"].get<double>())) {
      ++tl.skipped_;
      continue;
    }
    ReplayRecord r;
    r.t_s = j["t"].get<double>();
    r.type = j["type"].get<std::string>();
    r.text = std::string(line);
    if (r.type == "session_start") {
      tl.sim_ = bool_or(j, "sim", false);
      tl.session_ = text_or(j, "session");
      tl.condition_ = text_or(j, "condition");
      if (j.contains("clock_origin_ns") && j["clock_origin_ns"].is_number_integer())
        tl.clock_origin_ns_ = j["clock_origin_ns"].get<std::int64_t>();
    }
    tl.records_.push_back(std::move(r));
  }
  // Records are written in the order they are made; a scan's `body` records carry the scan's
  // time, which may lie a little before records written earlier. The timeline is in time order.
  std::stable_sort(tl.records_.begin(), tl.records_.end(),
                   [](const ReplayRecord& a, const ReplayRecord& b) { return a.t_s < b.t_s; });
  for (const ReplayRecord& r : tl.records_) tl.duration_s_ = std::max(tl.duration_s_, r.t_s);
  return tl;
}

ReplayTimeline ReplayTimeline::load(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "events.jsonl";
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}", file.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str());
}

std::size_t ReplayTimeline::upper_bound(double t) const {
  return static_cast<std::size_t>(
      std::upper_bound(records_.begin(), records_.end(), t,
                       [](double v, const ReplayRecord& r) { return v < r.t_s; }) -
      records_.begin());
}

ConsoleSnapshot ReplayTimeline::state_at(double t) const {
  ReplayFold fold;
  const std::size_t end = upper_bound(t);
  for (std::size_t i = 0; i < end; ++i) fold.apply(records_[i]);
  fold.set_time(t);
  return fold.snapshot();
}

ConsoleSnapshot ReplayFold::initial() {
  ConsoleSnapshot s;
  s.fsm_state.set("IDLE");
  return s;
}

void ReplayFold::apply(const ReplayRecord& r) {
  const json j = json::parse(r.text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return;
  s_.t_s = r.t_s;
  const std::string& type = r.type;
  if (type == "session_start") {
    s_.sim = bool_or(j, "sim", false);
  } else if (type == "state") {
    s_.fsm_state.set(text_or(j, "to"));
  } else if (type == "situation") {
    s_.have_situation = true;
    const auto sit = parse_situation(text_or(j, "situation"));
    s_.situation.recognised = sit.value_or(Situation::UNKNOWN);
    s_.situation.raw = s_.situation.recognised;
    s_.situation.alpha_rad = rad_or_zero(j, "alpha_deg");
    s_.situation.beta_rad = rad_or_zero(j, "beta_deg");
    s_.situation.theta_rad = rad_or_zero(j, "theta_deg");
  } else if (type == "action") {
    const std::string phase = text_or(j, "phase");
    if (phase == "start") {
      s_.action_running = true;
      s_.action.set(text_or(j, "action"));
      s_.action_seq = static_cast<std::uint32_t>(count_or(j, "seq"));
      s_.action_since_s = r.t_s;
    } else if (phase == "end") {
      s_.action_running = false;
    }
  } else if (type == "episode") {
    s_.episode_started = true;
    s_.episode_outcome.set(text_or(j, "outcome"));
  } else if (type == "body") {
    // One record per person per scan, all with the scan's time: a new time starts a new set.
    if (r.t_s != bodies_t_) {
      bodies_t_ = r.t_s;
      s_.bodies.count = 0;
    }
    s_.have_bodies = true;
    if (s_.bodies.count < BodySet::kMaxBodies) {
      BodyEstimate& b = s_.bodies.bodies[s_.bodies.count];
      b.id = static_cast<std::uint32_t>(count_or(j, "id"));
      b.pose = Pose2{number_or(j, "x", 0.0), number_or(j, "y", 0.0), rad_or_zero(j, "theta_deg")};
      b.distance_m = number_or(j, "distance", 0.0);
      b.confidence = number_or(j, "confidence", 0.0);
      // The target first, as the live snapshot has it.
      if (bool_or(j, "target", false) && s_.bodies.count > 0)
        std::swap(s_.bodies.bodies[0], s_.bodies.bodies[s_.bodies.count]);
      ++s_.bodies.count;
    }
  } else if (type == "head") {
    s_.have_head = true;
    s_.head.visible = bool_or(j, "visible", false);
    s_.head.x_m = number_or(j, "x", 0.0);
    s_.head.y_m = number_or(j, "y", 0.0);
    s_.head.z_m = number_or(j, "z", 0.0);
    s_.head.yaw_rad = rad_or_zero(j, "yaw_deg");
    s_.head.pitch_rad = rad_or_zero(j, "pitch_deg");
    s_.head.roll_rad = rad_or_zero(j, "roll_deg");
    s_.head.confidence = number_or(j, "confidence", 0.0);
  } else if (type == "ptu") {
    s_.have_ptu = true;
    s_.ptu.connected = true;
    s_.ptu.pan_rad = rad_or_zero(j, "pan_deg");
    s_.ptu.tilt_rad = rad_or_zero(j, "tilt_deg");
    s_.ptu.moving = bool_or(j, "moving", false);
  } else if (type == "gaze") {
    s_.have_gaze = true;
    s_.gaze_crossing = bool_or(j, "crossing", false);
  } else if (type == "loop_stats") {
    s_.ticks = count_or(j, "ticks");
    s_.overruns = count_or(j, "overruns");
    s_.missed_ticks = count_or(j, "missed_ticks");
    s_.period_mean_ms = number_or(j, "period_mean_ms", 0.0);
    s_.period_max_ms = number_or(j, "period_max_ms", 0.0);
    s_.cost_mean_ms = number_or(j, "cost_mean_ms", 0.0);
    s_.cost_max_ms = number_or(j, "cost_max_ms", 0.0);
    s_.records_lost = count_or(j, "records_lost");
  } else if (type == "fault") {
    const std::size_t d = device_index(text_or(j, "device"));
    if (d < s_.devices.size()) {
      ConsoleDevice& dev = s_.devices[d];
      dev.watched = true;
      const std::string what = text_or(j, "what");
      if (what == "garbage") {
        dev.garbage += std::max<std::uint64_t>(1, count_or(j, "count"));
      } else if (bool_or(j, "recovered", false)) {
        dev.up = true;
      } else {
        dev.up = false;
        dev.last_fault = fault_code(what);
        ++dev.downs;
      }
      if (!bool_or(j, "recovered", false) || what == "garbage") ++s_.faults;
    }
  } else if (type == "hold") {
    s_.holding = text_or(j, "phase") == "start";
  }
  // A device that has sent data is up (the record has no "device up" line of its own).
  if (type == "body" || type == "situation") {
    if (!s_.devices[0].watched) s_.devices[0] = ConsoleDevice{true, true, 0, 0, 0};
  }
  if (type == "ptu" && !s_.devices[1].watched) s_.devices[1] = ConsoleDevice{true, true, 0, 0, 0};
}

ReplayScans ReplayScans::parse(std::string_view scip, std::string_view times,
                               std::int64_t origin_ns, const LaserGeometry& geometry) {
  ReplayScans out;
  // The chunks: "byte_offset host_time_ns" per read, offsets ascending.
  std::vector<std::pair<std::uint64_t, std::int64_t>> chunks;
  std::size_t pos = 0;
  while (pos < times.size()) {
    std::size_t end = times.find('\n', pos);
    if (end == std::string_view::npos) end = times.size();
    const std::string line(times.substr(pos, end - pos));
    pos = end + 1;
    unsigned long long offset = 0;
    long long ns = 0;
    if (std::sscanf(line.c_str(), "%llu %lld", &offset, &ns) != 2) continue;
    if (!chunks.empty() && offset < chunks.back().first) continue;  // not ascending: damaged
    chunks.emplace_back(offset, ns);
  }
  scip::ReplyParser parser;
  auto scan = std::make_unique<LaserScan>();
  ConsolePoints points;
  for (std::size_t i = 0; i < chunks.size() && out.size() < kMaxScans; ++i) {
    const std::uint64_t from = chunks[i].first;
    const std::uint64_t to = i + 1 < chunks.size() ? chunks[i + 1].first : scip.size();
    if (from >= scip.size() || to <= from) continue;
    const double t = static_cast<double>(chunks[i].second - origin_ns) / 1e9;
    parser.feed_all(std::span<const char>(scip.data() + from, std::min<std::uint64_t>(to, scip.size()) - from),
                    [&](const scip::Reply& reply) {
                      if (out.size() >= kMaxScans) return;
                      if (scip::decode_scan(reply, *scan) != scip::DecodeError::kNone) return;
                      if (static_cast<std::size_t>(scan->first_step) + scan->count > LaserScan::kMaxSteps)
                        return;
                      scan_to_console_points(*scan, geometry, points);
                      out.t_s_.push_back(t);
                      out.points_.push_back(points);
                    });
  }
  return out;
}

ReplayScans ReplayScans::load(const std::filesystem::path& dir,
                              std::optional<std::int64_t> origin_ns,
                              const LaserGeometry& geometry, std::string* note) {
  const auto read = [](const std::filesystem::path& f, std::string& text) {
    std::ifstream in(f, std::ios::binary);
    if (!in) return false;
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
    return true;
  };
  std::string scip, times;
  if (!read(dir / "laser.scip", scip) || !read(dir / "laser.scip.times", times)) {
    if (note) *note = "no laser.scip with laser.scip.times: no laser points";
    return {};
  }
  if (!origin_ns) {
    if (note) *note = "session_start has no clock_origin_ns: no laser points";
    return {};
  }
  ReplayScans s = parse(scip, times, *origin_ns, geometry);
  if (note) *note = fmt::format("{} laser scans", s.size());
  return s;
}

const ConsolePoints* ReplayScans::at(double t) const {
  const auto it = std::upper_bound(t_s_.begin(), t_s_.end(), t);
  if (it == t_s_.begin()) return nullptr;
  const std::size_t i = static_cast<std::size_t>(it - t_s_.begin()) - 1;
  return t - t_s_[i] < 1.0 ? &points_[i] : nullptr;
}

ReplayFeed::ReplayFeed(ReplayTimeline timeline, const ConsoleScene& scene, ReplayScans scans)
    : timeline_(std::move(timeline)), scans_(std::move(scans)) {
  std::string s = scene_json(scene);
  s.pop_back();  // the object's closing brace: the replay's facts go in
  s += fmt::format(
      ",\"replay\":{{\"duration_s\":{:.3f},\"records\":{},\"skipped_lines\":{},\"scans\":{}}}}}",
      timeline_.duration_s(), timeline_.records().size(), timeline_.skipped_lines(),
      scans_.size());
  scene_ = std::move(s);
}

void ReplayFeed::seek(double t, std::vector<std::string>* records) {
  t_ = std::clamp(t, 0.0, timeline_.duration_s());
  fold_.reset();
  next_ = 0;
  const std::size_t end = timeline_.upper_bound(t_);
  for (; next_ < end; ++next_) {
    const ReplayRecord& r = timeline_.records()[next_];
    fold_.apply(r);
    if (records != nullptr && !replay_frequent(r.type)) records->push_back(r.text);
  }
  fold_.set_time(t_);
  changed_ = true;
}

bool ReplayFeed::poll(Nanos now, std::string& snapshot, std::vector<std::string>& records) {
  if (reset_) {
    // The clients' timelines start again, then the session's story up to the new time.
    reset_ = false;
    records.emplace_back("{\"type\":\"reset\"}");
    seek(t_, &records);
  }
  if (have_now_ && playing_) {
    const double t = std::min(t_ + to_seconds(now - last_now_) * speed_, timeline_.duration_s());
    const std::size_t end = timeline_.upper_bound(t);
    for (; next_ < end; ++next_) {
      const ReplayRecord& r = timeline_.records()[next_];
      fold_.apply(r);
      records.push_back(r.text);
    }
    if (t != t_) changed_ = true;
    t_ = t;
    fold_.set_time(t_);
    if (t_ >= timeline_.duration_s()) playing_ = false;  // the end: paused there
  }
  have_now_ = true;
  last_now_ = now;
  if (!changed_) return false;
  changed_ = false;
  snapshot = snapshot_json(fold_.snapshot(), scans_.at(t_));
  snapshot.pop_back();
  snapshot += fmt::format(",\"replay\":{{\"playing\":{},\"speed\":{},\"duration_s\":{:.3f}}}}}",
                          playing_ ? "true" : "false", speed_, timeline_.duration_s());
  return true;
}

bool ReplayFeed::request_override(OverrideAction, std::string* why) {
  if (why) *why = "a replay cannot be steered: the session is over";
  return false;
}

bool ReplayFeed::replay_control(const ReplayControl& c, Nanos now, std::string*) {
  if (c.speed) speed_ = *c.speed;
  if (c.t_s) {
    t_ = std::clamp(*c.t_s, 0.0, timeline_.duration_s());
    reset_ = true;
  }
  if (c.playing) {
    playing_ = *c.playing;
    if (playing_ && t_ >= timeline_.duration_s()) {  // play at the end starts again
      t_ = 0.0;
      reset_ = true;
    }
  }
  last_now_ = now;
  changed_ = true;
  return true;
}

}  // namespace eyecontact::console
