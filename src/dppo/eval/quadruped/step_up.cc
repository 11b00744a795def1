#include "dppo/eval/quadruped/step_up.h"

#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dppo/util/json.h"

namespace dppo {

namespace {

StepUpRow run_height(const StepUpOptions& options, double height, double beta) {
  char scene[64];
  std::snprintf(scene, sizeof scene, "step:%.4f", height);
  // trials start 1-2 m before the step (scenes.h: its edge is 1 m ahead of the scene's start),
  // spread across the 8 m wide tile
  TrialSetup setup = trial_setup(options, beta);
  setup.scene = scene;
  setup.offsets = spread_starts(options.trials, 1.0, 3.0, options.seed);
  setup.duration = options.duration;
  setup.approach_x = 1.0 - kApproachDistance;
  setup.probes = {{"1.0 m before", 0.0}, {"0.5 m before", 0.5}, {"edge", 1.0}};
  const auto records = run_trials(setup, [&](const RobotView& robot, TrialRecord& record) {
    const mjModel* m = robot.model;
    const double edge_x = robot.scene_start.x + 1.0;
    for (int foot : robot.feet) {
      const mjtNum* p = robot.data->geom_xpos + 3 * foot;
      record.tried |= p[0] > edge_x + 0.03 && p[2] > height - 0.03 + m->geom_size[3 * foot];
    }
    record.succeeded = robot.data->qpos[0] > edge_x + 0.5 && robot.data->qpos[2] > height + 0.3;
  });
  return {height, beta, tally(records)};
}

}  // namespace

std::vector<StepUpRow> step_up_experiment(const StepUpOptions& options) {
  for (double height : options.heights) {
    if (!(height > 0 && height <= 1.5)) {
      throw std::invalid_argument("stepup: step height " + std::to_string(height) +
                                  " m: expected a height in (0, 1.5] m (a step up)");
    }
  }
  return run_trial_cells<StepUpRow>(options, options.heights, [&](double height, double beta) {
    return run_height(options, height, beta);
  });
}

std::string format_step_up(const std::vector<StepUpRow>& rows) {
  std::ostringstream out;
  out << "step m    beta " << outcome_columns_header() << "\n";
  char line[64];
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, "%6.2f %7.2f ", r.height, r.beta);
    out << line << outcome_columns(r.outcomes) << "\n";
  }
  return out.str();
}

std::string step_up_json(const std::vector<StepUpRow>& rows) {
  std::vector<std::pair<std::string, const TrialOutcomes*>> cells;
  for (const auto& r : rows) cells.emplace_back(std::to_string(r.height), &r.outcomes);
  const auto pooled = pooled_probes(cells);  // over the betas of each height
  Json all = Json::array();
  for (size_t k = 0; k < rows.size(); ++k) {
    Json row = {{"step_height", rows[k].height}, {"beta", rows[k].beta}};
    add_outcome_json(rows[k].outcomes, row, pooled[k]);
    all.push_back(row);
  }
  return json_text(all);
}

}  // namespace dppo
