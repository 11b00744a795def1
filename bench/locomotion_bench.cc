// Speed of the locomotion task on this machine, next to the raw physics of the same model and
// terrain measured in the same run:
//   build/bench/locomotion_bench [--envs 4096] [--steps 50] [--variant flat|rough|hfield_flat|all]
//                                [--set KEY=VALUE ...]  (a config key, e.g. locomotion.physics.*)
// (MuJoCo's solver and contact settings: bench/physics_bench.cc)
// Prints, per variant: raw mj_step/s (1 and 2 threads, with MuJoCo's collision and solver
// shares), env policy steps/s (1 and 2 threads) and what they cost on top of mj_step, the split
// of step() into physics / observation / the rest, memory per env, and actor inference time.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_clock.h"
#include "dppo/config/config_file.h"
#include "dppo/config/task_registry.h"
#include "dppo/env/thread_pool.h"
#include "dppo/nn/actor_critic.h"
#include "dppo/tasks/locomotion/locomotion_env.h"
#include "dppo/util/openblas.h"

namespace dppo {
namespace {

using bench::Clock;
using bench::clock_us;
using bench::seconds;

double resident_mb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * 4096.0 / 1e6;
}

struct Raw {
  double steps_per_s = 0, collision_share = 0, solver_share = 0;
};

// `count` robots in the default pose, spread over the terrain's tiles.
std::vector<MjDataPtr> standing_robots(const LocomotionWorld& world, int count) {
  const mjModel* m = world.models[0].get();
  std::vector<MjDataPtr> data;
  for (int i = 0; i < count; ++i) {
    data.emplace_back(mj_makeData(m));
    mjData* d = data.back().get();
    if (world.terrain) {
      const auto& t = *world.terrain;
      const auto& o = t.origin((i / t.cols) % t.rows, i % t.cols);
      d->qpos[0] = o[0], d->qpos[1] = o[1], d->qpos[2] = o[2] + 0.6;
    }
    for (int j = 0; j < kNumJoints; ++j) d->qpos[7 + j] = default_joint_angles()[j];
  }
  return data;
}

// mj_step alone on robots held toward the default pose by PD, after `settle` unmeasured steps.
Raw raw_physics(const mjModel* m, std::vector<MjDataPtr>& data, int settle, int steps,
                int threads) {
  const auto& pose = default_joint_angles();
  auto run = [&](int begin, int end, int n) {
    for (int s = 0; s < n; ++s) {
      for (int i = begin; i < end; ++i) {
        mjData* d = data[i].get();
        for (int j = 0; j < kNumJoints; ++j) {
          d->ctrl[j] = 80.0 * (pose[j] - d->qpos[7 + j]) - 2.0 * d->qvel[6 + j];
        }
        mj_step(m, d);
      }
    }
  };
  const int count = static_cast<int>(data.size());
  ThreadPool pool(threads);
  pool.parallel_for(count, [&](int b, int e) { run(b, e, settle); });
  for (auto& d : data) std::memset(d->timer, 0, sizeof(d->timer));
  const auto start = Clock::now();
  pool.parallel_for(count, [&](int b, int e) { run(b, e, steps); });
  Raw raw;
  raw.steps_per_s = static_cast<double>(count) * steps / seconds(start);
  double step = 0, collision = 0, solver = 0;
  for (auto& d : data) {
    step += d->timer[mjTIMER_STEP].duration;
    collision += d->timer[mjTIMER_POS_COLLISION].duration;
    solver += d->timer[mjTIMER_CONSTRAINT].duration;
  }
  raw.collision_share = collision / step, raw.solver_share = solver / step;
  return raw;
}

struct EnvRun {
  double steps_per_s = 0, mb_per_env = 0;
  double replay_steps_per_s = 0;  // raw mj_step continuing from the env's own states
  StepProfile profile;
};

// The env batch under random actions (N(0, 0.5)), as a fresh policy would drive it.
EnvRun env_steps(const TrainConfig& config, bool rough, int count, int steps, int threads) {
  TrainConfig c = config;
  c.env.num_threads = threads;
  const double before = resident_mb();
  const TaskContext context = task_context(c);
  auto env = rough ? make_locomotion_rough(c.locomotion, context, {}, count)
                   : make_locomotion_flat(c.locomotion, context, {}, count);
  EnvRun run;
  env->reset(1);
  run.mb_per_env = (resident_mb() - before) / count;
  Rng rng(2);
  std::normal_distribution<float> normal(0.f, 0.5f);
  std::vector<float> actions(static_cast<size_t>(count) * kNumJoints);
  auto advance = [&](int n) {
    for (int s = 0; s < n; ++s) {
      for (auto& a : actions) a = normal(rng);
      env->step(actions);
    }
  };
  advance(10);
  auto& pool = dynamic_cast<EnvPool&>(*env);
  std::vector<StepProfile> start_profiles;
  for (int i = 0; i < count; ++i) {
    start_profiles.push_back(dynamic_cast<const LocomotionEnv&>(pool.env(i)).profile());
  }
  const auto start = Clock::now();
  advance(steps);
  run.steps_per_s = static_cast<double>(count) * steps / seconds(start);
  for (int i = 0; i < count; ++i) {
    const auto& p = dynamic_cast<const LocomotionEnv&>(pool.env(i)).profile();
    run.profile.physics_s += p.physics_s - start_profiles[i].physics_s;
    run.profile.observation_s += p.observation_s - start_profiles[i].observation_s;
    run.profile.total_s += p.total_s - start_profiles[i].total_s;
  }
  // the same robots in the same states (standing, walking, falling) under raw mj_step
  const mjModel* m = dynamic_cast<const LocomotionEnv&>(pool.env(0)).model();
  std::vector<MjDataPtr> copies;
  for (int i = 0; i < count; ++i) {
    copies.emplace_back(mj_makeData(m));
    mj_copyData(copies.back().get(), m, dynamic_cast<const LocomotionEnv&>(pool.env(i)).data());
  }
  run.replay_steps_per_s = raw_physics(m, copies, 0, steps, threads).steps_per_s;
  return run;
}

double inference_ms(const TrainConfig& config, int num_obs, int count) {
  ActorCritic policy(PolicyShape{num_obs, kNumJoints, num_obs - 1, config.critic.outputs()},
                     config.policy);
  torch::NoGradGuard no_grad;
  const auto obs = torch::randn({count, num_obs});
  policy->deterministic_action(policy->normalize(obs));
  const auto start = Clock::now();
  for (int k = 0; k < 10; ++k) policy->deterministic_action(policy->normalize(obs));
  return seconds(start) * 100.0;
}

// variants: flat (a plane), rough (legged_gym's terrain mix), hfield_flat (the rough task's
// height field with every tile flat: the price of the height field itself)
void report(const std::string& variant, int count, int steps,
            const std::vector<std::string>& overrides) {
  const bool rough = variant != "flat";
  TrainConfig config;
  config.task = rough ? "locomotion_rough" : "locomotion_flat";
  if (variant == "hfield_flat") config.locomotion.terrain.type = "flat";
  for (const auto& o : overrides) apply_override(config, o);
  validate(config);
  auto world = make_locomotion_world(config.locomotion, task_context(config), {}, rough);
  const int decimation = config.locomotion.control.decimation;
  std::printf("\n== %s, %d envs ==\n", variant.c_str(), count);
  auto robots = standing_robots(*world, count);
  const mjModel* m = world->models[0].get();
  const Raw raw1 = raw_physics(m, robots, 100, steps * decimation / 2, 1);
  const Raw raw2 = raw_physics(m, robots, 0, steps * decimation / 2, 2);
  robots.clear();
  std::printf(
      "raw mj_step/s: 1 thread %.0f, 2 threads %.0f (x%.2f); collision %.0f%%, "
      "solver %.0f%% of mj_step\n",
      raw1.steps_per_s, raw2.steps_per_s, raw2.steps_per_s / raw1.steps_per_s,
      100 * raw1.collision_share, 100 * raw1.solver_share);
  const EnvRun env1 = env_steps(config, rough, count, steps, 1);
  const EnvRun env2 = env_steps(config, rough, count, steps, 2);
  const StepProfile& p = env1.profile;
  std::printf(
      "env policy steps/s: 1 thread %.0f, 2 threads %.0f (x%.2f) = %.0f mj_step/s "
      "equivalent on 2 threads\n",
      env1.steps_per_s, env2.steps_per_s, env2.steps_per_s / env1.steps_per_s,
      env2.steps_per_s * decimation);
  std::printf(
      "env cost on top of its own mj_step calls (1 thread): %.1f%% (observation %.1f%%, "
      "contacts + rewards + commands %.1f%%); batching and threads %.1f%%\n",
      100 * (p.total_s - p.physics_s) / p.physics_s, 100 * p.observation_s / p.physics_s,
      100 * (p.total_s - p.physics_s - p.observation_s) / p.physics_s,
      100 * (count * static_cast<double>(steps) / env1.steps_per_s - p.total_s) / p.physics_s);
  std::printf(
      "env vs raw mj_step on the env's own states (1 thread): %.0f vs %.0f mj_step/s: "
      "the env adds %.1f%% (standing robots step %.1fx faster than these)\n",
      env1.steps_per_s * decimation, env1.replay_steps_per_s,
      100 * (env1.replay_steps_per_s / (env1.steps_per_s * decimation) - 1),
      raw1.steps_per_s / env1.replay_steps_per_s);
  MjDataPtr one(mj_makeData(world->models[0].get()));
  std::printf("memory: %.2f MB per env (resident growth / envs; one mjData is %.2f MB)\n",
              env1.mb_per_env, (one->nbuffer + one->nstack * sizeof(mjtNum)) / 1e6);
  for (const auto& hidden : {std::vector<int>{128, 64, 32}, std::vector<int>{512, 256, 128}}) {
    config.policy.actor_hidden = config.policy.critic_hidden = hidden;
    std::printf("actor inference [%d x %d], hidden %d-%d-%d: %.1f ms per policy step\n", count,
                locomotion_num_obs(rough), hidden[0], hidden[1], hidden[2],
                inference_ms(config, locomotion_num_obs(rough), count));
  }
}

}  // namespace
}  // namespace dppo

int main(int argc, char** argv) {
  dppo::ensure_openblas_coretype(argv);
  int count = 4096, steps = 50;
  std::string variant = "all";
  std::vector<std::string> overrides;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--envs")
      count = std::stoi(argv[i + 1]);
    else if (key == "--steps")
      steps = std::stoi(argv[i + 1]);
    else if (key == "--variant")
      variant = argv[i + 1];
    else if (key == "--set")
      overrides.push_back(argv[i + 1]);
  }
  mjcb_time = dppo::clock_us;  // MuJoCo's own timers: collision and solver shares
  torch::set_num_threads(2);
  for (const std::string v : {"flat", "rough", "hfield_flat"}) {
    if (variant == "all" || variant == v) dppo::report(v, count, steps, overrides);
  }
}
