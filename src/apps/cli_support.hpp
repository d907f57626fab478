#pragma once
// Command-line handling shared by eyecontactd and eyecontact: help and version go to stdout with
// exit 0; any other parse error is one line on stderr plus a usage hint, exit 2.

#include <CLI/CLI.hpp>

#include <iostream>
#include <string>

namespace eyecontact::apps {

// Parses; returns -1 when the program should go on, else the exit code to return now.
inline int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::ParseError& e) {
    // --help (of the program or of the subcommand given) and --version: stdout, exit 0.
    if (e.get_exit_code() == 0) return app.exit(e);
    const std::string name = app.get_name();
    std::cerr << name << ": " << e.what() << "\nTry '" << name << " --help' for usage.\n";
    return 2;
  }
}

}  // namespace eyecontact::apps
