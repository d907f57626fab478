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
//
// Batched (Options::batch_bytes > 0; the fast lockstep simulation only): no thread and no queue.
// submit() copies the finished line into one buffer, under a mutex, and writes the buffer with
// one write() when the next line would not fit, at flush() and at stop(); the buffer holds whole
// lines only, so the file still grows by whole records, in order. A crash (SIGKILL, SIGSEGV)
// loses what was not yet flushed: at most one batch. A failing disk keeps the batch and retries
// it at the next submit() that needs room (a record that finds no room is counted lost, as a
// full queue's would be) and at stop() for up to its drain time.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "eyecontact/core/clock.hpp"
#include "eyecontact/core/doorbell.hpp"
#include "eyecontact/core/mpsc_queue.hpp"
#include "eyecontact/core/record.hpp"
#include "eyecontact/core/record_sink.hpp"
#include "eyecontact/core/spsc_queue.hpp"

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
    // 0: the threaded writer above, one write() per record (real time). > 0: batched writing
    // of this many bytes at most (at least 2 records' worth; no thread, no queue): a fast
    // lockstep session, whose records are written by the thread that makes them.
    std::size_t batch_bytes = 0;
  };
  // The batch of a fast lockstep session: ≈ 360 records, ≈ 12 s of a simulated session.
  static constexpr std::size_t kLockstepBatchBytes = 64 * 1024;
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
  // Before start(), threaded writer only: every record written is also offered to `tap` (the
  // operator console's view of the record, console/server.hpp; the ROS 2 bridge's), after its
  // write(); a full tap drops the copy (counted by the queue), never the record. One consumer
  // thread per tap; up to kTaps taps.
  static constexpr std::size_t kTaps = 2;
  void tap(SpscQueue<Record>* tap) {
    for (auto& t : taps_)
      if (t == nullptr) {
        t = tap;
        return;
      }
  }
  // Any thread; lock-free, never blocks (unless wait_when_full), never allocates. False when the
  // record was lost (counted). The record is copied. Batched: takes the batch's mutex and
  // writes the batch when the record does not fit (never allocates either).
  bool submit(Record& record) override;
  // Batched: writes the batch now (one attempt; a failure keeps it). Threaded: nothing to do,
  // each record is written as it comes.
  void flush();
  // Writes what is queued or batched (up to `drain_for` of retrying a failing disk), syncs and
  // closes.
  void stop(Nanos drain_for = std::chrono::milliseconds(500));
  bool batched() const { return options_.batch_bytes > 0; }

  Stats stats() const;
  const std::string& path() const { return options_.path; }

 private:
  struct Slot {
    Record record;
  };
  void run();
  bool write_line(std::string_view line);  // true when written completely
  // Writes data[done..] (done advances with each partial write); true when all is written.
  bool write_all(std::string_view data, std::size_t& done);
  void announce_losses();
  void sync_if_due(bool force);
  bool submit_batched(Record& record);
  bool flush_batch_locked();  // batch_mutex_ held; true when the batch is empty afterwards
  bool stop_batched(Nanos drain_for);  // false when it had stopped before

  Options options_;
  const Clock& clock_;
  Nanos origin_;
  int fd_ = -1;
  MpscQueue<Slot> queue_;
  std::array<SpscQueue<Record>*, kTaps> taps_{};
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

  // Batched writing (batch_bytes > 0).
  std::mutex batch_mutex_;
  std::unique_ptr<char[]> batch_;
  std::size_t batch_len_ = 0;      // bytes in batch_
  std::size_t batch_done_ = 0;     // of which already written (a short write)
  std::uint64_t batch_records_ = 0;  // whole records in batch_
  bool batch_stopped_ = false;
};

}  // namespace eyecontact
