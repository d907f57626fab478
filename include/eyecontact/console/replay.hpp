#pragma once
// The operator console over a recorded session (`eyecontact replay SESSION_DIR --console …`).
//
// ReplayTimeline: a session's events.jsonl as a timeline, deterministic — state_at(t) folds the
// records up to session time t into the same ConsoleSnapshot the live loop publishes (so the
// page and its JSON are the same), records_between(t0, t1] gives the records in between. Any
// folder the review tool reads: a truncated file (a session killed mid-line) loses only the
// torn last line; lines that are not JSON objects with a numeric `t` are skipped and counted.
//
// ReplayFeed: a ConsoleFeed that plays the timeline — play, pause, seek and speed from
// POST /api/replay — on the console thread's clock.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "eyecontact/console/server.hpp"
#include "eyecontact/console/snapshot.hpp"

namespace eyecontact::console {

struct ReplayRecord {
  double t_s = 0.0;
  std::string type;
  std::string text;  // the line as recorded, without its newline
};

class ReplayTimeline {
 public:
  // From the text of an events.jsonl.
  static ReplayTimeline parse(std::string_view jsonl);
  // <dir>/events.jsonl; throws std::runtime_error naming the file when it cannot be read.
  static ReplayTimeline load(const std::filesystem::path& dir);

  const std::vector<ReplayRecord>& records() const { return records_; }
  std::size_t skipped_lines() const { return skipped_; }
  double duration_s() const { return duration_s_; }
  bool sim() const { return sim_; }
  const std::string& session() const { return session_; }
  const std::string& condition() const { return condition_; }
  // session_start's clock_origin_ns (none in sessions recorded before it was added).
  std::optional<std::int64_t> clock_origin_ns() const { return clock_origin_ns_; }

  // The session's state at time t (records with t_s <= t), as the loop would have shown it.
  ConsoleSnapshot state_at(double t) const;
  // Index of the first record with t_s > t.
  std::size_t upper_bound(double t) const;

 private:
  std::vector<ReplayRecord> records_;
  std::size_t skipped_ = 0;
  double duration_s_ = 0.0;
  bool sim_ = false;
  std::string session_, condition_;
  std::optional<std::int64_t> clock_origin_ns_;
};

// Folds records into a snapshot, one at a time (ReplayTimeline::state_at, and the feed as it
// plays forward).
class ReplayFold {
 public:
  void apply(const ReplayRecord& r);
  void reset() { *this = ReplayFold(); }
  const ConsoleSnapshot& snapshot() const { return s_; }
  void set_time(double t) { s_.t_s = t; }

 private:
  ConsoleSnapshot s_ = initial();
  static ConsoleSnapshot initial();
  double bodies_t_ = -1.0;
};

// The laser's scans of a recorded session, for the room view: laser.scip (the bytes the laser
// sent) decoded with the driver's own parser, each scan timed by laser.scip.times (the host time
// its bytes arrived) minus session_start's clock_origin_ns. At most kMaxScans (the first ones:
// ≈ 55 min at 10 Hz), every second step.
class ReplayScans {
 public:
  static constexpr std::size_t kMaxScans = 32768;
  // Empty (and *note says why) when the files are missing, or the record has no origin.
  static ReplayScans load(const std::filesystem::path& dir,
                          std::optional<std::int64_t> clock_origin_ns,
                          const LaserGeometry& geometry, std::string* note);
  // The capture's bytes and times as text, for the tests and the fuzzer.
  static ReplayScans parse(std::string_view scip, std::string_view times,
                           std::int64_t clock_origin_ns, const LaserGeometry& geometry);
  std::size_t size() const { return t_s_.size(); }
  // The newest scan at or before t, when it is less than 1 s old; null otherwise.
  const ConsolePoints* at(double t) const;

 private:
  std::vector<double> t_s_;
  std::vector<ConsolePoints> points_;
};

class ReplayFeed final : public ConsoleFeed {
 public:
  // `scene`: the session's (scene_from_config of its config.yaml), with the replay's facts added.
  ReplayFeed(ReplayTimeline timeline, const ConsoleScene& scene, ReplayScans scans = {});

  bool poll(Nanos now, std::string& snapshot, std::vector<std::string>& records) override;
  const std::string& scene() const override { return scene_; }
  bool request_override(OverrideAction action, std::string* why) override;
  bool replay_control(const ReplayControl& control, Nanos now, std::string* why) override;

  double t_s() const { return t_; }
  bool playing() const { return playing_; }
  double speed() const { return speed_; }

 private:
  void seek(double t, std::vector<std::string>* records);
  ReplayTimeline timeline_;
  ReplayScans scans_;
  std::string scene_;
  ReplayFold fold_;
  std::size_t next_ = 0;   // the next record to apply
  double t_ = 0.0;         // the replay's session time
  double speed_ = 1.0;
  bool playing_ = true;
  bool have_now_ = false;
  Nanos last_now_{0};
  bool changed_ = true;    // a snapshot is due even when paused
  bool reset_ = false;     // the clients' timelines start again (a seek)
};

}  // namespace eyecontact::console
