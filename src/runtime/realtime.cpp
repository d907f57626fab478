#include "eyecontact/runtime/realtime.hpp"

#include <link.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include "eyecontact/core/logging.hpp"

namespace eyecontact {

namespace {

// The loop's stack that is faulted in (and so locked) before the first tick: far more than a
// tick uses, a small part of the main thread's 8 MiB.
constexpr std::size_t kStackPrefault = 256 * 1024;

[[gnu::noinline]] void prefault_stack() {
  [[maybe_unused]] volatile unsigned char stack[kStackPrefault];
  for (std::size_t i = 0; i < kStackPrefault; i += 4096) stack[i] = 0;
}

// dl_iterate_phdr visits the main program first: its loadable segments are the daemon's own code
// and data (every eyecontact library is linked into it statically), read in and locked now.
int lock_main_program(dl_phdr_info* info, std::size_t, void* data) {
  auto* error = static_cast<int*>(data);
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_LOAD || ph.p_memsz == 0) continue;
    const std::uintptr_t begin = (info->dlpi_addr + ph.p_vaddr) & ~(page - 1);
    const std::uintptr_t end = info->dlpi_addr + ph.p_vaddr + ph.p_memsz;
    if (mlock(reinterpret_cast<const void*>(begin), end - begin) != 0 && *error == 0)
      *error = errno;
  }
  return 1;  // the main program only
}

}  // namespace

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
    // MCL_ONFAULT: every page the daemon has touched stays resident, and every page it touches
    // from now on is locked as it comes in. Without it MCL_CURRENT reads in and locks every page
    // of every mapped library — Debian's OpenCV brings in some 280 of them, most of which the
    // daemon never runs — and the robot daemon's resident set grows from ≈95 MiB to ≈450 MiB
    // (docs/performance.md). What the loop needs is locked eagerly: the daemon's own image and
    // the loop's stack.
    int ok = mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT);
    if (ok != 0 && errno == EINVAL) ok = mlockall(MCL_CURRENT | MCL_FUTURE);  // before Linux 4.4
    else r.memlock_on_fault = ok == 0;
    if (ok == 0) {
      r.memlock_granted = true;
      int image_error = 0;
      dl_iterate_phdr(lock_main_program, &image_error);
      if (image_error != 0) r.memlock_error = std::strerror(image_error);
      prefault_stack();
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
  if (result.memlock_granted && !result.memlock_error.empty())
    logging::get("loop")->warn("memory locked, but not the daemon's own image at once: {}",
                               result.memlock_error);
}

void set_thread_name(const char* name) {
  char buf[16];
  std::strncpy(buf, name, sizeof buf - 1);
  buf[sizeof buf - 1] = '\0';
  pthread_setname_np(pthread_self(), buf);
}

}  // namespace eyecontact
