// The cell loop's output for the long evaluation commands (eval, calibrate, stepup, course,
// navigate): a progress line on a terminal and the finished rows kept on a stop.
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "commands.h"
#include "dppo/util/files.h"

namespace dppo::cli {

namespace {

std::string duration_text(double seconds) {
  char text[32];
  const long s = std::lround(seconds);
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, s / 60 % 60);
  } else {
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  }
  return text;
}

}  // namespace

CLI::Validator in_range(double low, double high, bool open_low) {
  char name[96];
  std::snprintf(name, sizeof name, "%s%g, %g]", open_low ? "(" : "[", low, high);
  const std::string range = name;
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        const bool number = end != text.c_str() && *end == '\0';
        if (number && std::isfinite(x) && (open_low ? x > low : x >= low) && x <= high) return "";
        return "expected a finite number in " + range + ", got '" + text + "'";
      },
      "in " + range);
}

CLI::Validator seed_value() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 20 &&
                            text.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        if (digits) std::strtoull(text.c_str(), nullptr, 10);
        if (digits && errno != ERANGE) return "";
        return "expected an integer in [0, 18446744073709551615], got '" + text + "'";
      },
      "in [0, 2^64)");
}

CLI::Validator beta_value() { return in_range(-100, 100); }

CellProgress cell_progress(const std::shared_ptr<CellCount>& count) {
  CellProgress progress;
  progress.stop = stop_on_signals();  // the cell in progress finishes, no other starts
  const bool terminal = isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  progress.on_done = [count, terminal, start](int done, int total) {
    *count = {done, total};
    if (!terminal) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "\r%d of %d cells, %s, ETA %s   %s", done, total,
                 duration_text(elapsed).c_str(),
                 duration_text(elapsed / done * (total - done)).c_str(), done == total ? "\n" : "");
  };
  return progress;
}

int keep_rows(const CellCount& count, const std::string& table, const std::string& json,
              const std::string& out) {
  std::cout << table;
  const bool partial = count.total < 0 || count.done < count.total;
  const std::string file = partial ? out + ".partial" : out;
  if (!out.empty()) write_file_atomically(file, json);
  if (!partial) return 0;
  std::cerr << "interrupted after " << count.done << " of "
            << (count.total < 0 ? std::string("?") : std::to_string(count.total))
            << " cells: the finished rows are above" << (out.empty() ? "" : " and in " + file)
            << "\n";
  return 130;
}

}  // namespace dppo::cli
