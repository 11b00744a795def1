// `dppo report`: scripts/report/report.py (figures and an HTML page from runs and tables) run by
// the Python the build found, from the installed share/dppo/scripts or the source tree.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "commands.h"

namespace dppo::cli {

namespace {

struct ReportArgs {
  std::vector<std::string> paths;
  std::string out, title;
};

// report.py beside an installed dppo (PREFIX/bin/dppo -> PREFIX/share/dppo/scripts), else the
// source tree the binary was built from
std::filesystem::path report_script() {
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  const auto installed = exe.parent_path().parent_path() / "share/dppo/scripts/report/report.py";
  if (!error && std::filesystem::exists(installed)) return installed;
  const std::filesystem::path source = DPPO_SOURCE_DIR "/scripts/report/report.py";
  if (std::filesystem::exists(source)) return source;
  throw std::runtime_error("report: scripts/report/report.py not found (looked in " +
                           installed.string() + " and " + source.string() + ")");
}

int run_report(const ReportArgs& args) {
  const std::string script = report_script().string();
  std::vector<std::string> argv = {DPPO_REPORT_PYTHON, script};
  argv.insert(argv.end(), args.paths.begin(), args.paths.end());
  argv.insert(argv.end(), {"--out", args.out});
  if (!args.title.empty()) argv.insert(argv.end(), {"--title", args.title});
  std::vector<char*> raw;
  for (auto& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  execv(raw[0], raw.data());  // returns only on failure
  throw std::runtime_error(std::string("report: cannot run ") + DPPO_REPORT_PYTHON + ": " +
                           std::strerror(errno) +
                           " (matplotlib: apt-get install python3-matplotlib)");
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto* command = app.add_subcommand(
      "report",
      "Figures and one self-contained HTML page from training runs (directories with "
      "metrics.jsonl) and tables (eval, stepup, course, navigate, calibrate --out): "
      "scripts/report/report.py.");
  auto args = std::make_shared<ReportArgs>();
  command->add_option("paths", args->paths, "runs, tables or directories of them (two deep)")
      ->required()
      ->check(CLI::ExistingPath);
  command->add_option("--out", args->out, "directory for index.html and the PNGs")->required();
  command->add_option("--title", args->title, "the page's title");
  command->callback([args] { run_command([&] { return run_report(*args); }); });
}

}  // namespace dppo::cli
