// dppo: risk-aware locomotion with Distributional PPO.
#include <torch/torch.h>

#include "commands.h"
#include "dppo/util/allocator.h"
#include "dppo/util/openblas.h"

// SIGINT and SIGTERM keep their default action (end the process at once) in every command but
// `train`, which finishes its step and keeps its last checkpoint: what the others write is
// written atomically, so ending them mid-way loses nothing.
int main(int argc, char** argv) {
  dppo::ensure_openblas_coretype(argv);
  dppo::keep_freed_memory_for_reuse();

  CLI::App app{
      "dppo: train, evaluate and deploy risk-aware policies with Distributional PPO.\n"
      "Run `dppo <command> --help` for the options of a command."};
  app.require_subcommand(1);
  dppo::cli::add_train_command(app);
  dppo::cli::add_eval_command(app);
  dppo::cli::add_config_command(app);
  dppo::cli::add_export_command(app);
#ifdef DPPO_WITH_VIZ
  dppo::cli::add_play_command(app);
  dppo::cli::add_record_command(app);
#endif
  dppo::cli::add_step_up_command(app);
  dppo::cli::add_course_command(app);
  dppo::cli::add_calibrate_command(app);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
