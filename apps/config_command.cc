// `dppo config`: a resolved config (from --task / --config / --set, or a run's) as TOML.
#include <iostream>

#include "commands.h"
#include "dppo/config/config_file.h"

namespace dppo::cli {

void add_config_command(CLI::App& app) {
  auto* command = app.add_subcommand(
      "config",
      "Print the resolved config as TOML, every key with its meaning and default: the sections "
      "the task and algorithm use (--all: every section), or a run's (--run / --checkpoint).");
  auto options = std::make_shared<ConfigOptions>();
  auto source = std::make_shared<CheckpointOptions>();
  auto all = std::make_shared<bool>(false);
  options->add_to(*command);
  source->add_to(*command);  // --run / --checkpoint: that run's resolved config
  command->add_flag("--all", *all, "every section, also those the task and algorithm do not use");
  command->callback([options, source, all] {
    run_command([&] {
      const bool from_run = !source->run.empty() || !source->checkpoint.empty();
      // a run's config, with --config / --set on top
      const TrainConfig config =
          from_run ? options->resolve(checkpoint_config(source->path())) : options->resolve();
      std::cout << to_toml(config, *all ? TomlSections::kAll : TomlSections::kUsed);
      return 0;
    });
  });
}

}  // namespace dppo::cli
