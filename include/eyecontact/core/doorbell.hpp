#pragma once
// Doorbell: wakes a worker thread that sleeps waiting for input. ring() is one non-blocking
// eventfd write — safe from the 30 Hz tick and from signal handlers. wait() is for worker
// threads only (it blocks up to a timeout). Many ringers, one waiter. The data itself travels in
// the queues; the doorbell only says "look".

#include <atomic>
#include <chrono>

namespace eyecontact {

class Doorbell {
 public:
  Doorbell();
  ~Doorbell();
  Doorbell(const Doorbell&) = delete;
  Doorbell& operator=(const Doorbell&) = delete;

  void ring() noexcept;
  // For a doorbell nobody waits on (a pipeline stepped in lockstep by one thread): ring() makes
  // no system call until silence(false). Set before any waiter starts.
  void silence(bool on) noexcept { silent_.store(on, std::memory_order_relaxed); }
  // Returns true if rung since the last wait (and clears it), false on timeout.
  bool wait(std::chrono::milliseconds timeout) noexcept;
  // The file descriptor, for poll()/Asio integration (readable when rung).
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
  std::atomic<bool> silent_{false};
};

}  // namespace eyecontact
