// `eyecontact config check FILE`: validates a config file the way the daemon will, without
// starting anything (for editing configs on a machine without the robot).

#include <iostream>

#include "eyecontact/core/config.hpp"
#include "registry.hpp"

EYECONTACT_COMMAND(add_config_check) {
  auto* check = eyecontact::apps::group(root, "config", "configuration files")
                    ->add_subcommand("check", "validate a config file; prints every problem");
  static std::string file;
  check->add_option("FILE", file, "YAML config file")->required();
  check->callback([&ctx] {
    try {
      eyecontact::load_config_file(file);
      std::cout << file << ": OK\n";
      ctx.exit_code = 0;
    } catch (const eyecontact::ConfigError& e) {
      std::cerr << e.what() << "\n";
      ctx.exit_code = 78;
    }
  });
}
