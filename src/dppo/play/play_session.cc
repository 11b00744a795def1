#include "dppo/play/play_session.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "dppo/checkpoint/checkpoint.h"
#include "dppo/config/config_file.h"
#include "dppo/config/make_algorithm.h"
#include "dppo/config/method.h"
#include "dppo/config/task_registry.h"
#include "dppo/env/thread_pool.h"
#include "dppo/util/join.h"

namespace dppo {

struct PlaySession::Impl {
  LoadedPolicy loaded;
  PolicyInfo info;
  PlayScene scene;
  std::vector<SpawnPose> starts;
  std::vector<std::unique_ptr<LocomotionEnv>> envs;
  std::vector<int> falls, fallen_steps;  // fallen_steps > 0: lying since that many steps
  std::vector<double> rewards;           // of the last step
  bool stochastic = false;
  torch::Generator generator = at::make_generator<at::CPUGeneratorImpl>(1);
  int hold_steps = 100;
  double time = 0;
  Rng rng{1};  // resets, in robot order
  // one per robot for its steps (an evaluation world draws nothing there: no noise, pushes or
  // new commands), so that robots step in parallel with the same results
  std::vector<Rng> step_rngs;
  std::unique_ptr<ThreadPool> pool;
};

namespace {

LoadedPolicy load_checked(const std::string& path) {
  LoadedPolicy loaded;
  try {
    loaded = load_policy(path);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a readable dppo checkpoint (" + e.what() + ")");
  }
  const std::string& task = loaded.config.task;
  if (!legged_robot(task)) {
    throw std::runtime_error(path + ": task '" + task + "' has no robot to show (play and " +
                             "record show the policies of " + join(legged_robot_tasks()) + ")");
  }
  return loaded;
}

}  // namespace

PlaySession::PlaySession(const SessionOptions& options) : impl_(std::make_unique<Impl>()) {
  auto& s = *impl_;
  s.loaded = load_checked(options.checkpoint);
  TrainConfig config = s.loaded.config;
  for (const auto& o : options.world_overrides) {
    check_world_override(o, config.task);
    apply_override(config, o);
  }
  validate(config);
  const bool scanning = legged_robot(config.task)->height_scan;
  s.scene = make_play_scene(options.scene, config.locomotion.terrain, options.seed);
  // a policy that reads the height scan needs a height field even on flat ground
  if (scanning && !s.scene.terrain) {
    s.scene = make_play_scene("flat:0", config.locomotion.terrain, options.seed);
    s.scene.name = options.scene;
  }
  config.locomotion.eval_randomize = false;
  config.locomotion.episode_length = 1e6;  // the operator decides when an episode ends
  TaskOptions task;
  task.evaluation = true;
  task.beta = neutral_beta(config.risk.metric);
  auto world = make_locomotion_world(config.locomotion, task_context(config), task, s.scene.terrain,
                                     scanning);
  s.starts = side_by_side(s.scene.start, options.robots, options.spacing);
  if (!options.start_offsets.empty()) {
    s.starts.clear();
    for (const auto& o : options.start_offsets) {
      s.starts.push_back({s.scene.start.x + o.x, s.scene.start.y + o.y, s.scene.start.yaw + o.yaw});
    }
  }
  for (size_t r = 0; r < s.starts.size(); ++r) {
    s.envs.push_back(std::make_unique<LocomotionEnv>(world, static_cast<int>(r)));
    s.envs.back()->set_spawn(s.starts[r]);
    // the penalty curriculum where training left it
    s.envs.back()->set_trained_steps(s.loaded.state.total_steps /
                                     std::max(1, s.loaded.config.env.num_envs));
  }
  s.falls.assign(s.starts.size(), 0);
  s.fallen_steps.assign(s.starts.size(), 0);
  s.rewards.assign(s.starts.size(), 0.0);
  s.hold_steps = std::max(1, static_cast<int>(options.fallen_hold / world->policy_dt));
  s.rng = Rng(options.seed);
  for (size_t r = 0; r < s.starts.size(); ++r)
    s.step_rngs.emplace_back(options.seed + 7919 * (r + 1));
  s.pool = std::make_unique<ThreadPool>(options.threads);
  s.stochastic = options.stochastic;
  s.generator = at::make_generator<at::CPUGeneratorImpl>(options.seed);
  s.info = {options.checkpoint,       config.task,        algorithm_name(config),
            s.loaded.state.iteration, config.risk.metric, config.risk.range(),
            discount(config)};
  s.loaded.policy->eval();
  reset();
}

PlaySession::~PlaySession() = default;

const PolicyInfo& PlaySession::info() const { return impl_->info; }
const PlayScene& PlaySession::scene() const { return impl_->scene; }
int PlaySession::robots() const { return static_cast<int>(impl_->envs.size()); }
const mjModel* PlaySession::model() const { return impl_->envs[0]->model(); }
const mjData* PlaySession::data(int robot) const { return impl_->envs.at(robot)->data(); }
mjData* PlaySession::data(int robot) { return impl_->envs.at(robot)->data(); }
double PlaySession::time() const { return impl_->time; }
int PlaySession::falls(int robot) const { return impl_->falls.at(robot); }
bool PlaySession::fallen(int robot) const { return impl_->fallen_steps.at(robot) > 0; }
double PlaySession::reward(int robot) const { return impl_->rewards.at(robot); }
double PlaySession::policy_dt() const {
  const auto& control = impl_->loaded.config.locomotion.control;
  return control.sim_dt * control.decimation;
}

void PlaySession::reset() {
  for (auto& env : impl_->envs) env->reset(impl_->rng);
  std::fill(impl_->fallen_steps.begin(), impl_->fallen_steps.end(), 0);
  impl_->time = 0;
}

void PlaySession::step(const TeleopState& state) {
  auto& s = *impl_;
  torch::NoGradGuard no_grad;
  const auto& shape = s.loaded.policy->shape();
  const int n = robots();
  auto obs = torch::empty({n, shape.num_obs});
  for (int r = 0; r < n; ++r) {
    if (r < static_cast<int>(state.commands.size())) {
      const auto& c = state.commands[r];
      s.envs[r]->set_command(c[0], c[1], c[2]);
    } else {
      s.envs[r]->set_command(state.vx, state.vy, state.yaw_rate);
    }
    if (r < static_cast<int>(state.betas.size())) s.envs[r]->set_beta(state.betas[r]);
    // the env writes the new command into its observation at this step's end (20 ms later)
    s.envs[r]->observe(obs[r].data_ptr<float>());
  }
  const auto normalized = s.loaded.policy->normalize(obs);
  const auto actions = (s.stochastic ? s.loaded.policy->sampled_action(normalized, s.generator)
                                     : s.loaded.policy->deterministic_action(normalized))
                           .contiguous();
  std::vector<Env::StepResult> results(n);
  s.pool->parallel_for(n, [&](int begin, int end) {
    for (int r = begin; r < end; ++r) {
      results[r] = s.envs[r]->step(actions[r].data_ptr<float>(), s.step_rngs[r]);
    }
  });
  for (int r = 0; r < n; ++r) {
    auto& env = *s.envs[r];
    const auto& result = results[r];
    s.rewards[r] = result.reward;
    int& lying = s.fallen_steps[r];
    if (lying > 0 && ++lying > s.hold_steps) {
      lying = 0;
      env.reset(s.rng);
    } else if (result.terminated && lying == 0) {
      lying = 1, ++s.falls[r];
    } else if (result.timed_out) {
      env.reset(s.rng);  // left the scene
    }
  }
  s.time += policy_dt();
}

ValueDistribution PlaySession::value_distribution(int robot, double beta) const {
  auto& s = *impl_;
  torch::NoGradGuard no_grad;
  auto obs = torch::empty({1, s.loaded.policy->shape().num_obs});
  s.envs.at(robot)->observe(obs.data_ptr<float>());
  const auto values =
      s.loaded.policy->critic_values(s.loaded.policy->normalize(obs)).to(torch::kDouble);
  ValueDistribution d;
  d.quantiles.assign(values.data_ptr<double>(), values.data_ptr<double>() + values.numel());
  std::sort(d.quantiles.begin(), d.quantiles.end());
  for (double q : d.quantiles) d.mean += q / d.quantiles.size();
  d.risk_value =
      d.quantiles.size() > 1 ? distorted_value(s.info.metric, beta, d.quantiles) : d.mean;
  return d;
}

TeleopState initial_state(const ViewOptions& options, const PolicyInfo& info) {
  TeleopState state;
  state.overlay = options.overlay;
  state.betas = options.betas;
  if (state.betas.empty()) state.betas = {neutral_beta(info.metric)};
  for (double b : state.betas) check_policy_beta(info.metric, info.beta, b, false);
  const TeleopLimits limits = teleop_limits(info.beta);
  const double bounds[] = {limits.max_vx, limits.max_vy, limits.max_yaw_rate};
  const char* names[] = {"vx", "vy", "yaw rate"};
  for (int k = 0; k < 3; ++k) {
    if (!(std::abs(options.command[k]) <= bounds[k])) {
      std::ostringstream m;
      m << "--command: " << names[k] << " " << options.command[k] << " is beyond the limit "
        << bounds[k] << (k < 2 ? " m/s" : " rad/s");
      throw std::invalid_argument(m.str());
    }
  }
  state.vx = options.command[0], state.vy = options.command[1];
  state.yaw_rate = options.command[2];
  return state;
}

double risk_aversion(RiskMetric metric, double beta) {
  return std::clamp(2.0 * (distort(metric, beta, 0.5) - 0.5), -1.0, 1.0);
}

}  // namespace dppo
