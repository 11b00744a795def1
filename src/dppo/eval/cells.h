// The cells of a long evaluation (a beta of a risk sweep or a calibration, a step height x beta,
// a route x beta, a route x planner): a
// progress report after each, and a stop request that lets the cell in progress finish and runs
// no more, so that an interrupted command keeps every finished row.
#pragma once

#include <atomic>
#include <functional>

namespace dppo {

struct CellProgress {
  const std::atomic<bool>* stop = nullptr;           // set: no new cell starts
  std::function<void(int done, int total)> on_done;  // after every cell

  bool stopped() const { return stop && stop->load(); }
  void done(int cells, int total) const {
    if (on_done) on_done(cells, total);
  }
};

}  // namespace dppo
