// Subcommands of the `dppo` program.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "dppo/checkpoint/checkpoint.h"
#include "dppo/config/train_config.h"
#include "dppo/eval/cells.h"

namespace dppo::cli {

// Options that build a TrainConfig: --task, --config FILE (repeatable: a terrain's file, then a
// method's), --set key=value (repeatable).
struct ConfigOptions {
  std::string task;
  std::vector<std::string> config_files;
  std::vector<std::string> overrides;
  int threads = 0;

  void add_to(CLI::App& command);
  // defaults < base_file (if any) < each --config in order < --set < --task < --threads;
  // validated
  TrainConfig resolve(const std::string& base_file = "") const;
  TrainConfig resolve(TrainConfig base) const;  // from `base` instead of a base file
};

// --checkpoint FILE or --run DIR (meaning DIR/latest.pt, or with --iteration N
// DIR/checkpoint_N.pt): exactly one.
struct CheckpointOptions {
  std::string checkpoint;
  std::string run;
  long iteration = -1;

  void add_to(CLI::App& command);
  std::string path() const;  // throws unless exactly one was given
};

// A checkpoint's policy with --set overrides applied to its config and --threads (0 = keep).
LoadedPolicy load_for_evaluation(const std::string& path, const std::vector<std::string>& overrides,
                                 int threads);

// --set key=value (repeatable) on a command that runs a trained policy: the world it is simulated
// in changes (e.g. --set locomotion.control.torque_limit=60), the policy does not.
void add_world_overrides(CLI::App& command, std::vector<std::string>& overrides);

// --threads N for a command that simulates robots: threads stepping the physics (1 = the caller
// only, 0 = every core); results do not depend on it.
void add_threads_option(CLI::App& command, int& threads);

// The range of a numeric option, checked as it is parsed: a finite number in [low, high] (or
// (low, high] with open_low), else an error naming the range. NaN and inf are refused everywhere
// (CLI11's PositiveNumber lets NaN through); every numeric option of the trial, view and
// evaluation commands takes one, so that a new option gets it by construction.
CLI::Validator in_range(double low, double high, bool open_low = false);
// A seed: an unsigned 64-bit integer in decimal (CLI11 would wrap "-1" and saturate past 2^64).
CLI::Validator seed_value();
// A beta as an option takes it: within +-100 (every metric's valid range lies inside; the metric's
// own range is checked once the policy is loaded).
CLI::Validator beta_value();
// --threads of every command: 0 (every core, or the config's) to kMaxThreads.
constexpr int kMaxThreads = 1024;

// The most robots one cell of a trial command or a recording simulates: each holds a MuJoCo data
// of about 0.6 MB, so 4096 robots are about 2.4 GB.
constexpr int kMaxRobotsPerCell = 4096;
// The longest trial a trial command runs, s of simulated time.
constexpr double kMaxTrialSeconds = 600;

// --allow-extrapolation: betas outside the range the policy was trained on are run, not refused.
void add_extrapolation_flag(CLI::App& command, bool& allow);

void add_train_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_config_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_export_scene_command(CLI::App& app);
void add_play_command(CLI::App& app);
void add_record_command(CLI::App& app);
void add_step_up_command(CLI::App& app);
void add_course_command(CLI::App& app);
void add_navigate_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_report_command(CLI::App& app);

// Catches SIGINT and SIGTERM: the first sets the returned flag (the command finishes what it is
// doing and keeps it), the second has the default action (ends the process at once).
const std::atomic<bool>* stop_on_signals();

// How many cells of a command ran: an interrupted command's rows are partial.
struct CellCount {
  int done = 0, total = -1;
};

// The stop request on Ctrl-C / SIGTERM (the cell in progress finishes, no other starts) and, on a
// terminal, a progress line (cells done, ETA); `count` follows the cells done (apps/cells.cc).
CellProgress cell_progress(const std::shared_ptr<CellCount>& count);

// Prints the finished rows and writes them to `out`; a command stopped before its last cell
// writes OUT.partial instead (never mistaken for a complete table) and exits 130.
int keep_rows(const CellCount& count, const std::string& table, const std::string& json,
              const std::string& out);

// "PATH: ALGORITHM on TASK, iteration N; SIGN CONVENTION": the header of an evaluation's table.
std::string policy_header(const std::string& path, const LoadedPolicy& loaded);

// A command's callback: runs body; an exception becomes one "error: ..." line and exit code 1,
// a nonzero result that exit code (both through CLI::RuntimeError).
void run_command(const std::function<int()>& body);

}  // namespace dppo::cli
