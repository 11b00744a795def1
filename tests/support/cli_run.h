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

}  // namespace dppo::testing
