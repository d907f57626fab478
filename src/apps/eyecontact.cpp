// eyecontact: the operator's tool — device bring-up (probe), emulators (emulate) and, as modules
// land, offline tracking, head-pose input and the study runner. Subcommands live in
// src/apps/commands/, one file each.

#include <iostream>

#include "cli_support.hpp"
#include "commands/registry.hpp"
#include "eyecontact/core/exit_code.hpp"
#include "eyecontact/core/version.hpp"

namespace eyecontact::apps {

std::vector<AddCommands>& registry() {
  static std::vector<AddCommands> r;
  return r;
}

CLI::App* group(CLI::App& root, const std::string& name, const std::string& description) {
  for (CLI::App* sub : root.get_subcommands([](CLI::App*) { return true; }))
    if (sub->get_name() == name) return sub;
  CLI::App* g = root.add_subcommand(name, description);
  g->require_subcommand(1);
  return g;
}

}  // namespace eyecontact::apps

int main(int argc, char** argv) {
  using namespace eyecontact::apps;
  CLI::App app{"eyecontact — the operator's tool for the eye-contact robot head", "eyecontact"};
  app.set_version_flag("--version", std::string("eyecontact ") + std::string(eyecontact::kVersion));
  app.require_subcommand(1);
  app.footer("\nExit codes: 0 ok; 1 the device or input failed; 2 bad command line.\n"
             "Run 'eyecontact COMMAND --help' for a command's options.");
  Context ctx;
  for (AddCommands add : registry()) add(app, ctx);
  try {
    if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  } catch (const std::exception& e) {
    std::cerr << "eyecontact: " << e.what() << "\n";
    return eyecontact::kExitFailure;
  }
  return ctx.exit_code;
}
