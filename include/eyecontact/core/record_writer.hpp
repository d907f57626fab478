#pragma once
// RecordWriter: the only writer of events.jsonl. Any thread may submit(); a dedicated thread
// appends each record with one write() on an O_APPEND descriptor, so after a crash (even SIGKILL)
// every complete line in the file is a whole record. fdatasync runs at most every
// fsync_interval (power loss is the only thing that can take more than that).
//
// Never blocks a producer: submit() is a lock-free push into a queue sized at start-up. Never
// loses a record silently: a full queue, an oversized record or a failing disk is counted in
// stats(), logged, and announced in the file itself by a `record_loss` record as soon as the
// writer can write again; a failing write is retried (the record is kept) until stop().

#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/doorbell.hpp"
#include "eyecontact/core/mpsc_queue.hpp"
#include "eyecontact/core/record.hpp"
#include "eyecontact/core/record_sink.hpp"

namespace eyecontact {

class RecordError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RecordWriter final : public RecordSink {
 public:
  struct Options {
    std::string path;                 // events.jsonl
    std::size_t queue_capacity = 4096;
    Nanos fsync_interval = std::chrono::seconds(1);
    Nanos retry_interval = std::chrono::milliseconds(200);
    // Fast simulation: a full queue makes submit() wait for the writer instead of losing the
    // record — there is no real-time promise to keep, and the record must be complete and
    // reproducible. Off (never block) for the real-time daemon.
    bool wait_when_full = false;
  };
  struct Stats {
    std::uint64_t submitted = 0;
    std::uint64_t written = 0;
    std::uint64_t lost_queue_full = 0;  // submit() found the queue full
    std::uint64_t lost_too_long = 0;    // record overflowed its buffer
    std::uint64_t lost_unwritten = 0;   // still unwritten when stop() gave up
    std::uint64_t write_errors = 0;     // failed write() calls (each retried)
    int last_errno = 0;
    std::uint64_t lost() const { return lost_queue_full + lost_too_long + lost_unwritten; }
  };

  // Opens (creates) the file for appending; throws RecordError naming the path and the reason
  // when it cannot. The queue holds queue_capacity records, rounded up to a power of two. `session_clock` stamps record_loss records; `origin` is the session start.
  RecordWriter(Options options, const Clock& session_clock, Nanos origin);
  ~RecordWriter();
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;

  void start();
  // Any thread; lock-free, never blocks (unless wait_when_full), never allocates. False when the
  // record was lost (counted). The record is copied.
  bool submit(Record& record) override;
  // Writes what is queued (up to `drain_for` of retrying a failing disk), syncs and closes.
  void stop(Nanos drain_for = std::chrono::milliseconds(500));

  Stats stats() const;
  const std::string& path() const { return options_.path; }

 private:
  struct Slot {
    Record record;
  };
  void run();
  bool write_line(std::string_view line);  // true when written completely
  void announce_losses();
  void sync_if_due(bool force);

  Options options_;
  const Clock& clock_;
  Nanos origin_;
  int fd_ = -1;
  MpscQueue<Slot> queue_;
  Doorbell doorbell_;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::int64_t> drain_deadline_ns_{0};
  SteadyClock io_clock_;  // retries, drain deadline and fsync pacing: real time always

  std::atomic<std::uint64_t> submitted_{0};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> lost_queue_full_{0};
  std::atomic<std::uint64_t> lost_too_long_{0};
  std::atomic<std::uint64_t> lost_unwritten_{0};
  std::atomic<std::uint64_t> write_errors_{0};
  std::atomic<int> last_errno_{0};
  std::uint64_t announced_lost_ = 0;  // writer thread only
  Nanos last_sync_{0};
  bool dirty_ = false;
  std::atomic<bool> error_reported_{false};
};

}  // namespace eyecontact
