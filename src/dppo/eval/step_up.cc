#include "dppo/eval/step_up.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "dppo/eval/risk_sweep.h"
#include "dppo/util/json.h"

namespace dppo {

namespace {

// Trials start 1-2 m before the step (scenes.h: its edge is 1 m ahead of the scene's start),
// spread across the 8 m wide tile, heading at it within +-0.2 rad.
std::vector<SpawnPose> trial_offsets(int trials, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> back(0.0, 1.0), across(-3.0, 3.0), yaw(-0.2, 0.2);
  std::vector<SpawnPose> offsets;
  for (int k = 0; k < trials; ++k) offsets.push_back({-back(rng), across(rng), yaw(rng)});
  return offsets;
}

struct Trial {
  bool touched_top = false, climbed = false;
  bool fell = false;  // before climbing: walking off the step's far end later does not count
};

// Watches one robot: a foot on the step's top surface, or the base on top of the step.
void observe_trial(const mjModel* m, const mjData* d, double edge_x, double height,
                   const std::vector<int>& feet, Trial& trial) {
  for (int foot : feet) {
    const mjtNum* p = d->geom_xpos + 3 * foot;
    trial.touched_top |= p[0] > edge_x + 0.03 && p[2] > height - 0.03 + m->geom_size[3 * foot];
  }
  trial.climbed |= d->qpos[0] > edge_x + 0.5 && d->qpos[2] > height + 0.3;
}

StepUpRow run_trials(const StepUpOptions& options, double height, double beta) {
  SessionOptions session_options;
  session_options.checkpoint = options.checkpoint;
  char scene[64];
  std::snprintf(scene, sizeof scene, "step:%.4f", height);
  session_options.scene = scene;
  session_options.fallen_hold = 2 * options.duration;  // the fallen stay down
  session_options.seed = options.seed;
  session_options.start_offsets = trial_offsets(options.trials, options.seed);
  PlaySession session(session_options);
  const double edge_x = session.scene().start.x + 1.0;
  std::vector<int> feet;
  for (const char* name : {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"}) {
    feet.push_back(mj_name2id(session.model(), mjOBJ_GEOM, name));
  }
  TeleopState state;
  state.vx = options.speed;
  state.betas.assign(options.trials, beta);
  std::vector<Trial> trials(options.trials);
  for (double t = 0; t < options.duration; t += session.policy_dt()) {
    session.step(state);
    for (int r = 0; r < options.trials; ++r) {
      observe_trial(session.model(), session.data(r), edge_x, height, feet, trials[r]);
      trials[r].fell |= !trials[r].climbed && session.fallen(r);
    }
  }
  StepUpRow row{height, beta, options.trials};
  for (int r = 0; r < options.trials; ++r) {
    const bool fell = trials[r].fell;
    const double share = 1.0 / options.trials;
    row.fell += fell * share;
    if (trials[r].climbed && !fell) {
      row.success += share;
    } else if (trials[r].touched_top || fell) {
      row.failure += share;
    } else {
      row.refusal += share;
    }
  }
  return row;
}

}  // namespace

std::vector<StepUpRow> step_up_experiment(const StepUpOptions& options) {
  std::vector<double> betas = options.betas;
  if (betas.empty()) betas = default_sweep_betas(load_policy(options.checkpoint).config);
  std::vector<StepUpRow> rows;
  for (double height : options.heights) {
    for (double beta : betas) rows.push_back(run_trials(options, height, beta));
  }
  return rows;
}

std::string format_step_up(const std::vector<StepUpRow>& rows) {
  std::ostringstream out;
  out << "step m    beta trials refusal failure success    fell\n";
  char line[128];
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, "%6.2f %7.2f %6d %7.3f %7.3f %7.3f %7.3f\n", r.height, r.beta,
                  r.trials, r.refusal, r.failure, r.success, r.fell);
    out << line;
  }
  return out.str();
}

std::string step_up_json(const std::vector<StepUpRow>& rows) {
  Json all = Json::array();
  for (const auto& r : rows) {
    all.push_back({{"step_height", r.height},
                   {"beta", r.beta},
                   {"trials", r.trials},
                   {"refusal", r.refusal},
                   {"failure", r.failure},
                   {"success", r.success},
                   {"fell", r.fell}});
  }
  return json_text(all);
}

}  // namespace dppo
