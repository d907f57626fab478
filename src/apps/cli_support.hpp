#pragma once
// Command-line handling shared by eyecontactd and eyecontact: help and version go to stdout with
// exit 0; any other parse error is one line on stderr plus a usage hint, exit 2.

#include <CLI/CLI.hpp>

#include <iostream>
#include <string>

#include "eyecontact/core/exit_code.hpp"

namespace eyecontact::apps {

// CLI11 (2.1) hands an option that needs a value the next word even when that word is another
// option (`--camera --check-config` sets the camera to "--check-config" and starts a session),
// and reads `--log-dir=` as "no value here" and takes the next word too. Either runs something
// other than what was asked, so both are refused. Returns the complaint, or empty.
inline std::string option_value_mix_up(CLI::App& app, int argc, char** argv) {
  CLI::App* current = &app;
  auto find = [&current](const std::string& name) -> const CLI::Option* {
    for (CLI::App* a = current; a != nullptr; a = a->get_parent())
      if (const CLI::Option* o = a->get_option_no_throw(name)) return o;
    return nullptr;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--") break;
    if (word.rfind("--", 0) != 0) {
      // A subcommand's name moves the lookup into it (`eyecontact probe laser --port …`).
      for (CLI::App* sub : current->get_subcommands([](CLI::App*) { return true; }))
        if (sub->check_name(word)) {
          current = sub;
          break;
        }
      continue;
    }
    const auto eq = word.find('=');
    const std::string name = word.substr(0, eq);
    const CLI::Option* o = find(name);
    if (o == nullptr || o->get_items_expected_min() == 0) continue;  // unknown, or a flag
    if (eq != std::string::npos) {
      if (eq + 1 == word.size()) return name + " needs a value after '='";
      continue;
    }
    if (i + 1 < argc) {
      const std::string next = argv[i + 1];
      if (next.rfind("--", 0) == 0 && next.size() > 2 && find(next.substr(0, next.find('='))))
        return name + " needs a value, not the option " + next;
    }
  }
  return {};
}

// Parses; returns -1 when the program should go on, else the exit code to return now.
inline int parse_command_line(CLI::App& app, int argc, char** argv) {
  if (const std::string why = option_value_mix_up(app, argc, argv); !why.empty()) {
    const std::string name = app.get_name();
    std::cerr << name << ": " << why << "\nTry '" << name << " --help' for usage.\n";
    return eyecontact::kExitUsage;
  }
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::ParseError& e) {
    // --help (of the program or of the subcommand given) and --version: stdout, exit 0.
    if (e.get_exit_code() == 0) return app.exit(e);
    const std::string name = app.get_name();
    std::cerr << name << ": " << e.what() << "\nTry '" << name << " --help' for usage.\n";
    return eyecontact::kExitUsage;
  }
}

}  // namespace eyecontact::apps#include "eyecontact/core/exit_code.hpp"

