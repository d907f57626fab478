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

#include <string>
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

// The emulators' stop signals: SIGINT, SIGTERM and SIGHUP (the terminal they ran in went away)
// call `handler`, so the emulator's destructor removes its link whichever ends it.
inline void on_stop_signals(void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
}

}  // namespace eyecontact::apps

#define EYECONTACT_COMMAND(fn)                                               \
  static void fn(CLI::App& root, ::eyecontact::apps::Context& ctx);          \
  static const ::eyecontact::apps::Registrar fn##_registrar{&fn};            \
  static void fn(CLI::App& root, ::eyecontact::apps::Context& ctx)
