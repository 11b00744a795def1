// What MuJoCo's solver and contact settings (locomotion.physics.*) cost and change on the rough
// task, all candidates in one run:
//   build/bench/physics_bench [--envs 512] [--steps 25] [--threads 1] [--only NAME]
// Per candidate: env policy steps/s under the same random actions (N(0, 0.5)) from the same reset;
// raw mj_step/s on the env's own final states (the robots then held by PD at the default pose),
// with MuJoCo's collision and solver shares, contacts and solver iterations per robot step; and
// how far the bases end from the reference setting's (robots whose episode ended in either run
// are left out of that distance and counted instead).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench_clock.h"
#include "dppo/config/task_registry.h"
#include "dppo/env/thread_pool.h"
#include "dppo/tasks/locomotion/locomotion_env.h"
#include "dppo/util/openblas.h"

namespace dppo {
namespace {

using bench::Clock;
using bench::clock_us;
using bench::seconds;

struct Candidate {
  std::string name;
  PhysicsConfig physics;
};

std::vector<Candidate> candidates() {
  auto with = [](auto change) {
    PhysicsConfig p;
    change(p);
    return p;
  };
  return {
      {"reference", {}},
      // the chaos floor: a change that should not matter, as far as the bases then drift
      {"tolerance1e-10", with([](auto& p) { p.tolerance = 1e-10; })},
      {"newton5", with([](auto& p) { p.iterations = 5; })},
      {"feet_friction", with([](auto& p) { p.friction = "feet"; })},
      {"pyramidal", with([](auto& p) { p.cone = "pyramidal"; })},
      {"pyramidal_newton5", with([](auto& p) { p.cone = "pyramidal", p.iterations = 5; })},
      {"pyramidal_newton1", with([](auto& p) { p.cone = "pyramidal", p.iterations = 1; })},
      {"pyramidal_feet", with([](auto& p) { p.cone = "pyramidal", p.friction = "feet"; })},
      {"pyramidal_feet_newton5",
       with([](auto& p) { p.cone = "pyramidal", p.friction = "feet", p.iterations = 5; })},
      {"pyramidal_cg20", with([](auto& p) { p.cone = "pyramidal", p.solver = "cg"; })},
      {"pyramidal_pgs20", with([](auto& p) { p.cone = "pyramidal", p.solver = "pgs"; })},
      {"elliptic_impratio1", with([](auto& p) { p.impratio = 1; })},
      {"elliptic_impratio10", with([](auto& p) { p.impratio = 10; })},
      {"pyramidal_pgs10_feet", with([](auto& p) {
         p.cone = "pyramidal", p.solver = "pgs", p.iterations = 10, p.friction = "feet";
       })},
      {"dppo_collider", with([](auto& p) { p.collider = "dppo"; })},
      {"dppo_collider_newton5", with([](auto& p) { p.collider = "dppo", p.iterations = 5; })},
  };
}

struct Outcome {
  double env_steps_per_s = 0, raw_steps_per_s = 0;
  double collision_share = 0, solver_share = 0, contacts = 0, solver_iterations = 0;
  double stack_share = 0, constraint_share = 0;  // most of mjData's stack / njmax any robot used
  std::vector<std::array<double, 3>> bases;
  std::vector<uint8_t> ended;  // an episode ended during the run
};

// mj_step alone from the env's states, robots held toward the default pose by PD.
void raw_physics(const mjModel* m, const EnvPool& pool, int steps, int threads, Outcome& out) {
  const int count = pool.num_envs();
  std::vector<MjDataPtr> data;
  for (int i = 0; i < count; ++i) {
    data.emplace_back(mj_makeData(m));
    mj_copyData(data.back().get(), m, dynamic_cast<const LocomotionEnv&>(pool.env(i)).data());
    std::memset(data.back()->timer, 0, sizeof(data.back()->timer));
  }
  const auto& pose = default_joint_angles();
  std::vector<double> contacts(count, 0), iterations(count, 0);
  ThreadPool workers(threads);
  const auto start = Clock::now();
  workers.parallel_for(count, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      mjData* d = data[i].get();
      for (int s = 0; s < steps; ++s) {
        for (int j = 0; j < kNumJoints; ++j) {
          d->ctrl[j] = 80.0 * (pose[j] - d->qpos[7 + j]) - 2.0 * d->qvel[6 + j];
        }
        mj_step(m, d);
        contacts[i] += d->ncon, iterations[i] += d->solver_iter;
      }
    }
  });
  out.raw_steps_per_s = static_cast<double>(count) * steps / seconds(start);
  double step = 0, collision = 0, solver = 0;
  for (int i = 0; i < count; ++i) {
    step += data[i]->timer[mjTIMER_STEP].duration;
    collision += data[i]->timer[mjTIMER_POS_COLLISION].duration;
    solver += data[i]->timer[mjTIMER_CONSTRAINT].duration;
    out.contacts += contacts[i] / (static_cast<double>(count) * steps);
    out.stack_share =
        std::max(out.stack_share, static_cast<double>(data[i]->maxuse_stack) / m->nstack);
    out.constraint_share =
        std::max(out.constraint_share, static_cast<double>(data[i]->maxuse_efc) / m->njmax);
    out.solver_iterations += iterations[i] / (static_cast<double>(count) * steps);
  }
  out.collision_share = collision / step, out.solver_share = solver / step;
}

Outcome run(const PhysicsConfig& physics, int count, int steps, int threads) {
  TrainConfig config;
  config.task = "locomotion_rough";
  config.locomotion.physics = physics;
  config.env.num_threads = threads;
  auto env = make_locomotion_rough(config.locomotion, task_context(config), {}, count);
  auto& pool = dynamic_cast<EnvPool&>(*env);
  env->reset(1);
  Outcome out;
  out.ended.assign(count, 0);
  Rng rng(2);
  std::normal_distribution<float> normal(0.f, 0.5f);
  std::vector<float> actions(static_cast<size_t>(count) * kNumJoints);
  double stepping = 0;
  for (int s = 0; s < steps; ++s) {
    for (auto& a : actions) a = normal(rng);
    const auto start = Clock::now();
    env->step(actions);
    stepping += seconds(start);
    for (int i = 0; i < count; ++i) {
      out.ended[i] |= env->terminated()[i] | env->timed_out()[i];
    }
  }
  out.env_steps_per_s = static_cast<double>(count) * steps / stepping;
  for (int i = 0; i < count; ++i) {
    const mjData* d = dynamic_cast<const LocomotionEnv&>(pool.env(i)).data();
    out.bases.push_back({d->qpos[0], d->qpos[1], d->qpos[2]});
  }
  const mjModel* m = dynamic_cast<const LocomotionEnv&>(pool.env(0)).model();
  raw_physics(m, pool, steps * config.locomotion.control.decimation, threads, out);
  return out;
}

// Median and 90th percentile of the base distance to the reference's, over robots alive in both.
std::array<double, 3> distance(const Outcome& a, const Outcome& reference) {
  std::vector<double> d;
  int ended = 0;
  for (size_t i = 0; i < a.bases.size(); ++i) {
    if (a.ended[i] || reference.ended[i]) {
      ended += a.ended[i] != reference.ended[i];
      continue;
    }
    double s = 0;
    for (int k = 0; k < 3; ++k) s += std::pow(a.bases[i][k] - reference.bases[i][k], 2);
    d.push_back(std::sqrt(s));
  }
  if (d.empty()) return {0, 0, static_cast<double>(ended)};
  std::sort(d.begin(), d.end());
  return {d[d.size() / 2], d[d.size() * 9 / 10], static_cast<double>(ended)};
}

}  // namespace
}  // namespace dppo

int main(int argc, char** argv) {
  dppo::ensure_openblas_coretype(argv);
  int count = 512, steps = 25, threads = 1;
  std::string only;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--envs") count = std::stoi(argv[i + 1]);
    if (key == "--steps") steps = std::stoi(argv[i + 1]);
    if (key == "--threads") threads = std::stoi(argv[i + 1]);
    if (key == "--only") only = argv[i + 1];
  }
  mjcb_time = dppo::clock_us;
  std::printf(
      "rough terrain, %d envs, %d policy steps (%.2f s), %d thread(s)\n"
      "%-24s %9s %9s %6s %6s %6s %6s %6s %6s %9s %9s %6s\n",
      count, steps, steps * 0.02, threads, "setting", "env/s", "raw/s", "coll%", "solv%", "ncon",
      "iters", "stack%", "efc%", "base50mm", "base90mm", "ended");
  dppo::Outcome reference;
  for (const auto& c : dppo::candidates()) {
    if (!only.empty() && c.name != only && c.name != "reference") continue;
    const auto out = dppo::run(c.physics, count, steps, threads);
    if (reference.bases.empty()) reference = out;
    const auto d = dppo::distance(out, reference);
    std::printf("%-24s %9.0f %9.0f %6.1f %6.1f %6.2f %6.2f %6.0f %6.0f %9.2f %9.2f %6.0f\n",
                c.name.c_str(), out.env_steps_per_s, out.raw_steps_per_s, 100 * out.collision_share,
                100 * out.solver_share, out.contacts, out.solver_iterations, 100 * out.stack_share,
                100 * out.constraint_share, 1e3 * d[0], 1e3 * d[1], d[2]);
    std::fflush(stdout);
  }
}
