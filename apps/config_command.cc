#include <iostream>

#include "commands.h"
#include "dppo/config/config_file.h"

namespace dppo::cli {

void add_config_command(CLI::App& app) {
  auto* command = app.add_subcommand(
      "config", "Print the resolved config as TOML, every key with its meaning and default.");
  auto options = std::make_shared<ConfigOptions>();
  options->add_to(*command);
  command->callback([options] {
    run_command([&] {
      std::cout << to_toml(options->resolve());
      return 0;
    });
  });
}

}  // namespace dppo::cli
