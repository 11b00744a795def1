// Learner benchmarks at legged_gym scale: 4096 envs x 24 steps, 235 observations, 12 actions,
// actor and critic [512, 256, 128], N = 200 quantiles, 5 epochs x 4 minibatches.
//   build/bench/dppo_bench [--benchmark_filter=...]
#include <ATen/CPUGeneratorImpl.h>
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <thread>

#include "dppo/algo/ppo.h"
#include "dppo/algo/sac.h"
#include "dppo/algo/sr_lambda.h"
#include "dppo/algo/value_losses.h"
#include "dppo/config/make_algorithm.h"
#include "dppo/config/train_config.h"
#include "dppo/risk/distortion_tensor.h"
#include "dppo/util/allocator.h"
#include "dppo/util/openblas.h"

namespace dppo {
namespace {

constexpr int64_t kEnvs = 4096, kSteps = 24, kObs = 235, kActions = 12, kQuantiles = 200;

TrainConfig legged_gym_config(const std::string& critic, const std::string& loss) {
  TrainConfig c;
  c.policy.actor_hidden = c.policy.critic_hidden = {512, 256, 128};
  c.critic.kind = kCriticKindNames.parse(critic);
  c.critic.loss = kValueLossNames.parse(loss);
  c.critic.num_quantiles = kQuantiles;
  return c;
}

// Each env's beta, repeated over the steps as in a rollout (beta changes with the command, every
// 10 s = 500 steps): [kSteps * kEnvs], step-major.
torch::Tensor env_betas() { return (torch::rand({kEnvs}) * 3 - 1.5).repeat({kSteps}); }

// A rollout with random content of the right shapes.
Rollout random_rollout(const PolicyShape& shape) {
  Rollout r(kSteps, kEnvs, shape);
  r.obs.normal_();
  r.actions.normal_();
  r.log_probs.normal_();
  r.means.normal_();
  r.beta.copy_(env_betas().view({kSteps, kEnvs}));
  r.rewards.normal_();
  r.terminated = (torch::rand({kSteps, kEnvs}) < 0.01).to(torch::kFloat);
  r.timed_out = (torch::rand({kSteps, kEnvs}) < 0.005).to(torch::kFloat);
  r.values.normal_();
  r.at_timeout.normal_();
  r.last_values.normal_();
  return r;
}

void BM_Update(benchmark::State& state, const std::string& critic, const std::string& loss) {
  const TrainConfig config = legged_gym_config(critic, loss);
  const PolicyShape shape = PolicyShape{kObs, kActions, kObs - 1, config.critic.outputs()};
  ActorCritic policy(shape, config.policy);
  Ppo ppo(policy, config.ppo, config.critic, config.risk.metric, kEnvs, kSteps, 1);
  Rollout rollout = random_rollout(shape);
  auto generator = at::make_generator<at::CPUGeneratorImpl>(1);
  ppo.compute_targets(rollout, generator);
  ppo.optimize(rollout, generator);  // warm-up: first touch of the buffers, the threads' start
  for (auto _ : state) ppo.optimize(rollout, generator);
  state.counters["samples_per_s"] = benchmark::Counter(
      static_cast<double>(kEnvs * kSteps * config.ppo.epochs), benchmark::Counter::kIsRate);
}

void BM_ComputeTargets(benchmark::State& state, const std::string& critic) {
  const TrainConfig config = legged_gym_config(critic, "energy");
  const PolicyShape shape = PolicyShape{kObs, kActions, kObs - 1, config.critic.outputs()};
  ActorCritic policy(shape, config.policy);
  Ppo ppo(policy, config.ppo, config.critic, config.risk.metric, kEnvs, kSteps, 1);
  Rollout rollout = random_rollout(shape);
  auto generator = at::make_generator<at::CPUGeneratorImpl>(1);
  for (auto _ : state) ppo.compute_targets(rollout, generator);
}

// The pieces of BM_ComputeTargets/quantile: the Wang-distorted value of every state's quantiles
// (done twice: the values and their successors) and the SR(lambda) targets without (0) and with (1)
// their sort.
void BM_DistortedValue(benchmark::State& state) {
  const auto quantiles = torch::randn({kEnvs * kSteps, kQuantiles});
  const auto beta = env_betas();
  for (auto _ : state)
    benchmark::DoNotOptimize(distorted_value(RiskMetric::kWang, quantiles, beta));
}

void BM_SrLambdaTargets(benchmark::State& state) {
  const auto samples = torch::randn({kSteps, kEnvs, kQuantiles});
  const auto next = torch::randn({kSteps, kEnvs, kQuantiles});
  const auto rewards = torch::randn({kSteps, kEnvs});
  const auto terminated = (torch::rand({kSteps, kEnvs}) < 0.01).to(torch::kFloat);
  auto generator = at::make_generator<at::CPUGeneratorImpl>(1);
  for (auto _ : state) {
    const auto targets =
        sr_lambda_targets(rewards, samples, next, terminated, terminated, 0.99, 0.95, generator);
    benchmark::DoNotOptimize(state.range(0) ? sorted_rows(targets) : targets);
  }
}

// One minibatch of value losses: the closed forms here against the pairwise definition.
void BM_EnergyClosedForm(benchmark::State& state) {
  const auto pred = torch::randn({state.range(0), kQuantiles}, torch::requires_grad());
  const auto target = torch::randn({state.range(0), kQuantiles});
  for (auto _ : state) energy_distance(pred, target).backward();
}

void BM_EnergyPairwise(benchmark::State& state) {
  const auto pred = torch::randn({state.range(0), kQuantiles}, torch::requires_grad());
  const auto target = torch::randn({state.range(0), kQuantiles});
  const auto pairs = [](const torch::Tensor& a, const torch::Tensor& b) {
    return (a.unsqueeze(2) - b.unsqueeze(1)).abs().mean({1, 2});
  };
  for (auto _ : state) {
    (2 * pairs(pred, target) - pairs(pred, pred) - pairs(target, target)).mean().backward();
  }
}

// One SAC / DSAC gradient step (critics, actor, temperature, Polyak) on a replay batch of 4096
// transitions: the unit of the off-policy update (configs/*/dsac.toml take 24 per iteration).
void BM_SacGradientStep(benchmark::State& state, const std::string& algorithm) {
  TrainConfig config =
      legged_gym_config(algorithm == "sac" ? "expected" : "quantile", "quantile_huber");
  config.algorithm = kAlgorithmNames.parse(algorithm);
  config.critic.num_quantiles = 100;  // as dppo's quadruped configs
  config.sac.replay_size = 8192;
  EnvSpec spec;
  spec.num_obs = kObs, spec.num_actions = kActions, spec.beta_column = kObs - 1;
  Sac sac(ActorCritic(policy_shape(config, spec), config.policy), config.sac, config.critic,
          config.risk.metric, 1);
  sac.replay().add({torch::randn({8192, kObs}), torch::rand({8192, kActions}) * 2 - 1,
                    torch::randn({8192}), torch::zeros({8192}), torch::randn({8192, kObs})});
  auto generator = at::make_generator<at::CPUGeneratorImpl>(1);
  for (auto _ : state) sac.gradient_step(sac.replay().sample(4096, generator));
}

void BM_QuantileHuber(benchmark::State& state) {
  const auto pred = torch::randn({4096, state.range(0)}, torch::requires_grad());
  const auto target = torch::randn({4096, state.range(0)});
  for (auto _ : state) quantile_huber_loss(pred, target, 1.0).backward();
}

void BM_Gemm(benchmark::State& state) {
  const int64_t n = state.range(0);
  const auto a = torch::randn({n, n}), b = torch::randn({n, n});
  for (auto _ : state) benchmark::DoNotOptimize(torch::mm(a, b));
  state.counters["GFLOPS"] =
      benchmark::Counter(2.0 * n * n * n * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_Gemm)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ComputeTargets, expected, "expected")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ComputeTargets, quantile, "quantile")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DistortedValue)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SrLambdaTargets)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EnergyClosedForm)->Arg(2048)->Arg(24576)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SacGradientStep, sac, "sac")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SacGradientStep, dsac, "dsac")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QuantileHuber)->Arg(1)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EnergyPairwise)->Arg(2048)->Unit(benchmark::kMillisecond);
// one update per repetition after a warm-up one; 3 repetitions: mean, median, stddev
BENCHMARK_CAPTURE(BM_Update, ppo, "expected", "energy")
    ->Iterations(1)
    ->Repetitions(3)
    ->DisplayAggregatesOnly(true)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_Update, dppo_energy, "quantile", "energy")
    ->Iterations(1)
    ->Repetitions(3)
    ->DisplayAggregatesOnly(true)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_Update, dppo_quantile_huber, "quantile", "quantile_huber")
    ->Iterations(1)
    ->Repetitions(3)
    ->DisplayAggregatesOnly(true)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace dppo

int main(int argc, char** argv) {
  dppo::ensure_openblas_coretype(argv);
  dppo::keep_freed_memory_for_reuse();
  torch::set_num_threads(static_cast<int>(std::thread::hardware_concurrency()));
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
