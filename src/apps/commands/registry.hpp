#pragma once
// The operator tool's subcommands. Each file in src/apps/commands/ adds its subcommands with
//
//   EYECONTACT_COMMAND(add_probe_laser) {   // (CLI::App& root, eyecontact::apps::Context& ctx)
//     auto* cmd = eyecontact::apps::group(root, "probe", "talk to a device")
//                     ->add_subcommand("laser", "…");
//     cmd->callback([&ctx, …] { ctx.exit_code = …; });
//   }
//
// and is picked up by src/apps/CMakeLists.txt; nothing else needs editing.

#include <CLI/CLI.hpp>
#include <signal.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

namespace eyecontact::apps {

struct Context {
  int exit_code = 0;
};

using AddCommands = void (*)(CLI::App& root, Context& ctx);

std::vector<AddCommands>& registry();

struct Registrar {
  explicit Registrar(AddCommands f) { registry().push_back(f); }
};

// The subcommand group `name` of root (created on first use), e.g. "emulate", "probe".
CLI::App* group(CLI::App& root, const std::string& name, const std::string& description);

// The stop signals of the emulators and of `replay`: SIGINT, SIGTERM and SIGHUP (the terminal
// they ran in went away). Constructed first, before any other thread exists: it blocks the three
// in the calling thread (so in every thread started after it) and one thread takes them with
// sigwait() and sets flag(). The command's loop polls the flag and its destructors remove the
// links, whichever signal ends it. No asynchronous handler: a handler's store can be deferred by
// the runtime it interrupts (ThreadSanitizer delays signals that land outside a blocking call)
// and was seen to be lost there, leaving an emulator running after SIGTERM. A thread that was
// already running (none is, today) still gets a handler that sets the same flag.
// One per process.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction sa {};
    sa.sa_handler = [](int) { flag_storage().store(true); };
    sigemptyset(&sa.sa_mask);
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
    sigemptyset(&set_);
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set_, sig);
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
    waiter_ = std::thread([this] {
      int sig = 0;
      while (sigwait(&set_, &sig) != 0) {
      }
      if (!quitting_.load()) flag_storage().store(true);
    });
  }
  ~StopSignals() {
    // Wake the waiter with a signal of its own (a no-op when a stop signal already woke it: it
    // stays blocked and pending). One that arrives now is taken or stays blocked; the command
    // ends either way.
    quitting_.store(true);
    pthread_kill(waiter_.native_handle(), SIGHUP);
    waiter_.join();
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  const std::atomic<bool>& flag() const { return flag_storage(); }
  bool stopped() const { return flag_storage().load(); }

 private:
  static std::atomic<bool>& flag_storage() {
    static std::atomic<bool> flag{false};
    return flag;
  }
  sigset_t set_{};
  std::atomic<bool> quitting_{false};
  std::thread waiter_;
};

}  // namespace eyecontact::apps

#define EYECONTACT_COMMAND(fn)                                               \
  static void fn(CLI::App& root, ::eyecontact::apps::Context& ctx);          \
  static const ::eyecontact::apps::Registrar fn##_registrar{&fn};            \
  static void fn(CLI::App& root, ::eyecontact::apps::Context& ctx)
