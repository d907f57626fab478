#pragma once
// Doorbell: wakes a worker thread that sleeps waiting for input. ring() is one non-blocking
// eventfd write — safe from the 30 Hz tick and from signal handlers. wait() is for worker
// threads only (it blocks up to a timeout). Many ringers, one waiter. The data itself travels in
// the queues; the doorbell only says "look".

#include <chrono>

namespace eyecontact {

class Doorbell {
 public:
  Doorbell();
  ~Doorbell();
  Doorbell(const Doorbell&) = delete;
  Doorbell& operator=(const Doorbell&) = delete;

  void ring() noexcept;
  // Returns true if rung since the last wait (and clears it), false on timeout.
  bool wait(std::chrono::milliseconds timeout) noexcept;
  // The file descriptor, for poll()/Asio integration (readable when rung).
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

}  // namespace eyecontact
