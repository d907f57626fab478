#include "eyecontact/core/record_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "eyecontact/core/logging.hpp"

namespace eyecontact {

RecordWriter::RecordWriter(Options options, const Clock& session_clock, Nanos origin)
    : options_(std::move(options)),
      clock_(session_clock),
      origin_(origin),
      // Batched writing needs no queue (a token one: the type has no empty state).
      queue_(options_.batch_bytes > 0 ? 2 : options_.queue_capacity) {
  if (options_.batch_bytes > 0) {
    options_.batch_bytes = std::max(options_.batch_bytes, 2 * Record::kCapacity);
    batch_ = std::make_unique_for_overwrite<char[]>(options_.batch_bytes);
  }
  fd_ = ::open(options_.path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw RecordError("cannot open the experiment record " + options_.path +
                      " for appending: " + std::strerror(errno));
  }
  last_sync_ = io_clock_.now();
}

RecordWriter::~RecordWriter() {
  stop();
  if (fd_ >= 0) ::close(fd_);
}

void RecordWriter::start() {
  if (batched() || thread_.joinable()) return;  // batched: written by the submitting thread
  thread_ = std::thread([this] { run(); });
}

bool RecordWriter::submit(Record& record) {
  submitted_.fetch_add(1, std::memory_order_relaxed);
  if (batched()) return submit_batched(record);
  if (record.overflowed()) {
    lost_too_long_.fetch_add(1, std::memory_order_relaxed);
    doorbell_.ring();
    return false;
  }
  record.line();  // close the line here, so the writer only copies bytes
  Slot slot{record};
  while (!queue_.try_push(slot)) {
    if (!options_.wait_when_full || stopping_.load(std::memory_order_relaxed) ||
        !thread_.joinable()) {
      lost_queue_full_.fetch_add(1, std::memory_order_relaxed);
      doorbell_.ring();
      return false;
    }
    doorbell_.ring();
    std::this_thread::yield();
  }
  doorbell_.ring();
  return true;
}

bool RecordWriter::submit_batched(Record& record) {
  if (record.overflowed()) {
    lost_too_long_.fetch_add(1, std::memory_order_relaxed);  // announced with the next batch
    return false;
  }
  const std::string_view line = record.line();
  std::lock_guard lock(batch_mutex_);
  if (batch_stopped_ ||
      (batch_len_ + line.size() > options_.batch_bytes && !flush_batch_locked())) {
    // Stopped, or the disk refuses the full batch: no room for this record.
    lost_queue_full_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  std::memcpy(batch_.get() + batch_len_, line.data(), line.size());
  batch_len_ += line.size();
  ++batch_records_;
  return true;
}

bool RecordWriter::flush_batch_locked() {
  if (batch_len_ > 0) {
    if (!write_all({batch_.get(), batch_len_}, batch_done_)) return false;
    written_.fetch_add(batch_records_, std::memory_order_relaxed);
    batch_len_ = 0;
    batch_done_ = 0;
    batch_records_ = 0;
  }
  announce_losses();
  sync_if_due(options_.fsync_interval.count() == 0);
  return true;
}

void RecordWriter::flush() {
  if (!batched()) return;
  std::lock_guard lock(batch_mutex_);
  if (!batch_stopped_) flush_batch_locked();
}

bool RecordWriter::stop_batched(Nanos drain_for) {
  std::lock_guard lock(batch_mutex_);
  if (batch_stopped_) return false;
  batch_stopped_ = true;
  // I/O deadlines are real time even when the session clock is virtual.
  const Nanos deadline = io_clock_.now() + drain_for;
  while (!flush_batch_locked()) {
    const Nanos now = io_clock_.now();
    if (now >= deadline) break;
    io_clock_.sleep_until(std::min(deadline, now + options_.retry_interval));
  }
  if (batch_len_ > 0) {
    lost_unwritten_.fetch_add(batch_records_);
    batch_len_ = 0;
    batch_done_ = 0;
    batch_records_ = 0;
  }
  sync_if_due(true);
  return true;
}

bool RecordWriter::write_line(std::string_view line) {
  std::size_t done = 0;
  return write_all(line, done);
}

bool RecordWriter::write_all(std::string_view line, std::size_t& done) {
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      write_errors_.fetch_add(1, std::memory_order_relaxed);
      last_errno_.store(err, std::memory_order_relaxed);
      if (!error_reported_.exchange(true)) {
        logging::get("record")->error("cannot write the experiment record {}: {}; records are "
                                      "kept and retried, losses will be counted",
                                      options_.path, std::strerror(err));
      }
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  dirty_ = true;
  if (error_reported_.exchange(false)) {
    logging::get("record")->warn("the experiment record {} is writable again", options_.path);
  }
  return true;
}

void RecordWriter::announce_losses() {
  const std::uint64_t lost = lost_queue_full_.load() + lost_too_long_.load();
  if (lost == announced_lost_) return;
  Record r(to_seconds(clock_.now() - origin_), "record_loss");
  r.field("lost", lost - announced_lost_)
      .field("lost_total", lost)
      .field("queue_full", lost_queue_full_.load())
      .field("too_long", lost_too_long_.load());
  if (write_line(r.line())) {
    logging::get("record")->error("{} records lost ({} queue full, {} too long)",
                                  lost - announced_lost_, lost_queue_full_.load(),
                                  lost_too_long_.load());
    announced_lost_ = lost;
  }
}

void RecordWriter::sync_if_due(bool force) {
  if (!dirty_) return;
  const Nanos now = io_clock_.now();
  if (force || now - last_sync_ >= options_.fsync_interval) {
    ::fdatasync(fd_);
    last_sync_ = now;
    dirty_ = false;
  }
}

void RecordWriter::run() {
  Slot slot;
  bool pending = false;  // slot holds a record whose write failed
  for (;;) {
    const bool stopping = stopping_.load(std::memory_order_acquire);
    if (stopping && pending && io_clock_.now().count() >= drain_deadline_ns_.load()) break;
    bool progress = false;
    while (true) {
      if (!pending) {
        if (!queue_.try_pop(slot)) break;
        pending = true;
      }
      if (!write_line(slot.record.line())) break;
      pending = false;
      progress = true;
      written_.fetch_add(1, std::memory_order_relaxed);
      for (SpscQueue<Record>* tap : taps_)
        if (tap != nullptr) tap->try_push(slot.record);
    }
    if (!pending) announce_losses();
    sync_if_due(options_.fsync_interval.count() == 0);
    if (stopping && !pending && !progress) break;  // nothing left: the last pass found none
    if (pending) {
      // The disk refused: wait and retry the same record (real time, even under a virtual
      // session clock — this is I/O, not simulation).
      doorbell_.wait(std::chrono::duration_cast<std::chrono::milliseconds>(options_.retry_interval));
    } else if (!progress) {
      doorbell_.wait(std::chrono::milliseconds(100));
    }
  }
  // Whatever is still queued could not be written before the deadline: count it.
  std::uint64_t unwritten = pending ? 1 : 0;
  while (queue_.try_pop(slot)) ++unwritten;
  if (unwritten > 0) lost_unwritten_.fetch_add(unwritten);
  sync_if_due(true);
}

void RecordWriter::stop(Nanos drain_for) {
  if (batched()) {
    if (!stop_batched(drain_for)) return;  // stopped before
  } else {
    if (!thread_.joinable()) return;
    // I/O deadlines are real time even when the session clock is virtual.
    drain_deadline_ns_.store((io_clock_.now() + drain_for).count());
    stopping_.store(true, std::memory_order_release);
    doorbell_.ring();
    thread_.join();
  }
  if (lost_unwritten_.load() > 0) {
    logging::get("record")->error("{} records could not be written to {}: {}",
                                  lost_unwritten_.load(), options_.path,
                                  std::strerror(last_errno_.load()));
  }
}

RecordWriter::Stats RecordWriter::stats() const {
  Stats s;
  s.submitted = submitted_.load();
  s.written = written_.load();
  s.lost_queue_full = lost_queue_full_.load();
  s.lost_too_long = lost_too_long_.load();
  s.lost_unwritten = lost_unwritten_.load();
  s.write_errors = write_errors_.load();
  s.last_errno = last_errno_.load();
  return s;
}

}  // namespace eyecontact
