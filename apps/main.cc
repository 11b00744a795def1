// dppo: risk-aware locomotion with Distributional PPO.
#include <torch/torch.h>

#include <csignal>

#include "commands.h"
#include "dppo/util/openblas.h"

namespace {
std::atomic<bool> g_stop_requested{false};

void on_signal(int) {
  // first Ctrl-C: finish the current step and exit with the last checkpoint; second: default
  g_stop_requested = true;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}
}  // namespace

int main(int argc, char** argv) {
  dppo::ensure_openblas_coretype(argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  CLI::App app{
      "dppo: train, evaluate and deploy risk-aware policies with Distributional PPO.\n"
      "Run `dppo <command> --help` for the options of a command."};
  app.require_subcommand(1);
  dppo::cli::add_train_command(app, g_stop_requested);
  dppo::cli::add_eval_command(app);
  dppo::cli::add_config_command(app);
  dppo::cli::add_export_command(app);
#ifdef DPPO_WITH_VIZ
  dppo::cli::add_play_command(app);
  dppo::cli::add_record_command(app);
#endif
  dppo::cli::add_step_up_command(app);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
