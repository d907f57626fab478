#pragma once
// Real-time requests for the loop thread: SCHED_FIFO and memory locking. Where the kernel or the
// user's limits refuse them the daemon says so once and carries on (it is not an error to run on
// a desktop kernel); what was granted goes into the log and session_start.

#include <string>

namespace eyecontact {

struct RealtimeResult {
  bool fifo_requested = false;
  bool fifo_granted = false;
  bool memlock_requested = false;
  bool memlock_granted = false;
  // Granted with MCL_ONFAULT: pages are locked as they are touched (the daemon's own image and
  // the loop's stack at once), not every page of every mapped library.
  bool memlock_on_fault = false;
  std::string fifo_error;     // why SCHED_FIFO was refused
  std::string memlock_error;  // why mlockall was refused (granted: why the image lock failed)
};

// Applies to the calling thread (SCHED_FIFO at `priority`, 0 = do not ask) and, for memory
// locking, to the whole process: mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT), the main
// program's segments mlock()ed and read in, and 256 KiB of the calling thread's stack touched. Never throws.
RealtimeResult request_realtime(int priority, bool lock_memory);
// Says once, on the `loop` logger, what was requested and refused (a warning each), so the
// operator knows the loop runs with normal scheduling or pageable memory.
void warn_realtime_refusals(const RealtimeResult& result, int priority);

// Names the calling thread (visible in top -H, gdb and the journal); at most 15 characters kept.
void set_thread_name(const char* name);

}  // namespace eyecontact
