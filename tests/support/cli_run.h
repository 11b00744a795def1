// Runs the real `dppo` program (and other commands) for end-to-end tests.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace dppo::testing {

struct CliResult {
  int exit_code;
  std::string output;  // stdout and stderr
};

// A shell command's exit code and output.
inline CliResult run_shell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  while (fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// `prefix` goes before the program (e.g. "env -u DISPLAY" or "xvfb-run -a").
inline CliResult run_cli(const std::string& args, const std::string& prefix = "") {
  return run_shell(prefix + " " + std::string(DPPO_CLI) + " " + args);
}

// A directory of that name under the temp directory, removed if it was there.
inline std::filesystem::path fresh_temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  return dir;
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

inline int count_lines(const std::filesystem::path& path) {
  std::ifstream file(path);
  int n = 0;
  for (std::string line; std::getline(file, line);) ++n;
  return n;
}

// the smallest risky_bridge run that trains and evaluates in a second
inline const std::string kTiny =
    "--task risky_bridge --threads 1 --set env.num_envs=16 --set runner.steps_per_env=8 "
    "--set critic.num_quantiles=8 --set policy.actor_hidden=[16] --set policy.critic_hidden=[16] ";

// Short names for the end-to-end tests of the command (cli_test.cc, cli_inputs_test.cc).
namespace cli {
using Result = CliResult;
inline Result run(const std::string& args) { return run_cli(args); }
inline std::filesystem::path fresh_dir(const std::string& name) {
  return fresh_temp_dir("dppo_cli_" + name);
}
inline std::string read(const std::filesystem::path& path) { return read_text(path); }
using testing::count_lines;
using testing::kTiny;
}  // namespace cli

}  // namespace dppo::testing
