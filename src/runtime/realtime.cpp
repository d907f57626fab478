#include "eyecontact/runtime/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

#include "eyecontact/core/logging.hpp"

namespace eyecontact {

RealtimeResult request_realtime(int priority, bool lock_memory) {
  RealtimeResult r;
  if (priority > 0) {
    r.fifo_requested = true;
    sched_param p{};
    p.sched_priority = priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    if (err == 0) {
      r.fifo_granted = true;
    } else {
      r.fifo_error = std::strerror(err);
      if (err == EPERM) r.fifo_error += " (needs CAP_SYS_NICE or an RLIMIT_RTPRIO / LimitRTPRIO=)";
    }
  }
  if (lock_memory) {
    r.memlock_requested = true;
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.memlock_granted = true;
    } else {
      r.memlock_error = std::strerror(errno);
      if (errno == ENOMEM || errno == EPERM)
        r.memlock_error += " (needs CAP_IPC_LOCK or a larger RLIMIT_MEMLOCK / LimitMEMLOCK=)";
    }
  }
  return r;
}

void warn_realtime_refusals(const RealtimeResult& result, int priority) {
  if (result.fifo_requested && !result.fifo_granted)
    logging::get("loop")->warn("SCHED_FIFO {} refused: {}; running with normal scheduling",
                               priority, result.fifo_error);
  if (result.memlock_requested && !result.memlock_granted)
    logging::get("loop")->warn("mlockall refused: {}; memory may be paged", result.memlock_error);
}

void set_thread_name(const char* name) {
  char buf[16];
  std::strncpy(buf, name, sizeof buf - 1);
  buf[sizeof buf - 1] = '\0';
  pthread_setname_np(pthread_self(), buf);
}

}  // namespace eyecontact
