// dppo: risk-aware locomotion with Distributional PPO.
#include <torch/torch.h>

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "dppo/util/allocator.h"
#include "dppo/util/edit_distance.h"
#include "dppo/util/openblas.h"

namespace {

using dppo::edit_distance;

// `dppo help [COMMAND]` is `dppo [COMMAND] --help`; an unknown command is named with the closest
// known one. Returns false (after printing why) when the command line cannot be run.
bool rewrite_command(const CLI::App& app, std::vector<std::string>& args) {
  if (args.size() < 2 || args[1].rfind("-", 0) == 0) return true;
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  if (args[1] == "help") {
    args.erase(args.begin() + 1);
    args.insert(args.begin() + std::min<size_t>(args.size(), 2), "--help");
    return rewrite_command(app, args);  // `dppo help trian` names the unknown command too
  }
  if (std::find(names.begin(), names.end(), args[1]) != names.end()) return true;
  const auto closest = std::min_element(names.begin(), names.end(), [&](auto& x, auto& y) {
    return edit_distance(args[1], x) < edit_distance(args[1], y);
  });
  std::cerr << "error: unknown command '" << args[1] << "'";
  if (closest != names.end() && edit_distance(args[1], *closest) <= 3) {
    std::cerr << "; did you mean '" << *closest << "'?";
  }
  std::cerr << " (commands:";
  for (const auto& n : names) std::cerr << " " << n;
  std::cerr << "; `dppo help COMMAND` for one)\n";
  return false;
}

}  // namespace

// SIGINT and SIGTERM keep their default action (end the process at once) in every command but
// `train` (finishes its step, keeps its last checkpoint) and eval, calibrate, stepup, course and
// navigate (stop after the cell in progress, eval abandoning it; keep the finished rows as
// OUT.partial): what the others write is written atomically, so ending them loses nothing.
int main(int argc, char** argv) {
  dppo::ensure_openblas_coretype(argv);
  dppo::keep_freed_memory_for_reuse();

  CLI::App app{
      "dppo: train, evaluate and deploy risk-aware policies with Distributional PPO.\n"
      "Run `dppo <command> --help` for the options of a command."};
  app.require_subcommand(1);
  app.set_version_flag("--version",
                       std::string("dppo " DPPO_VERSION " (commit " DPPO_GIT_COMMIT ")"));
  dppo::cli::add_train_command(app);
  dppo::cli::add_eval_command(app);
  dppo::cli::add_config_command(app);
  dppo::cli::add_export_command(app);
  dppo::cli::add_export_scene_command(app);
#ifdef DPPO_WITH_VIZ
  dppo::cli::add_play_command(app);
  dppo::cli::add_record_command(app);
#endif
  dppo::cli::add_step_up_command(app);
  dppo::cli::add_course_command(app);
  dppo::cli::add_navigate_command(app);
  dppo::cli::add_calibrate_command(app);
  dppo::cli::add_report_command(app);
  std::vector<std::string> args(argv, argv + argc);
  app.name(args[0]);  // as CLI11_PARSE names it in the usage line
  if (!rewrite_command(app, args)) return 1;
  std::vector<std::string> reversed(args.rbegin(), args.rend() - 1);  // CLI11 takes them reversed
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return 0;
}
