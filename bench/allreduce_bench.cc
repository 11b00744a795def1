// The collectives of data-parallel training between local processes over c10d Gloo (loopback):
// the gradient all-reduce of every minibatch step (the [512, 256, 128] actor + critic of
// locomotion_rough), the observation-normaliser sums and the stop agreement of every env step,
// and the per-iteration parameter fingerprint check.
//   build/bench/allreduce_bench [RANKS]      (default 2; each rank one process, one thread)
#include <sys/wait.h>
#include <torch/torch.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <vector>

#include "dppo/distributed/collective.h"
#include "dppo/distributed/data_parallel.h"
#include "dppo/nn/actor_critic.h"

namespace {

using namespace dppo;
using Clock = std::chrono::steady_clock;

// median and 90th percentile (microseconds) of `reps` timed calls after a warm-up
void time_it(Collective& c, const char* name, double bytes, const std::function<void()>& call) {
  for (int i = 0; i < 20; ++i) call();
  std::vector<double> us;
  for (int i = 0; i < 200; ++i) {
    const auto start = Clock::now();
    call();
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
  }
  std::sort(us.begin(), us.end());
  if (c.rank() != 0) return;
  const double median = us[us.size() / 2];
  std::printf("%-44s %10.0f B  median %9.1f us  p90 %9.1f us", name, bytes, median,
              us[us.size() * 9 / 10]);
  if (bytes > 1e4) std::printf("  %6.2f GB/s", bytes / median / 1e3);
  std::printf("\n");
}

void run_rank(int rank, int ranks, uint16_t port) {
  torch::set_num_threads(1);
  Collective c(World{rank, ranks, rank, "127.0.0.1", port}, std::chrono::milliseconds(60000));
  torch::manual_seed(1);  // the same initial parameters on every rank, as train() seeds them
  PolicyConfig config;
  config.actor_hidden = config.critic_hidden = {512, 256, 128};
  ActorCritic policy(PolicyShape{235, 12, 234, 100}, config);  // locomotion_rough, N = 100
  const auto parameters = policy->parameters();
  int64_t floats = 0;
  for (const auto& p : parameters) {
    p.mutable_grad() = torch::randn_like(p);
    floats += p.numel();
  }
  if (rank == 0) {
    std::printf(
        "%d ranks (processes) on loopback, c10d ProcessGroupGloo; actor + critic %lld "
        "parameters\n",
        ranks, static_cast<long long>(floats));
  }
  std::vector<double> kl{0.01};
  time_it(c, "gradients + KL (every minibatch step)", 4.0 * (floats + 1),
          [&] { average_gradients(c, parameters, kl); });
  const auto obs = torch::randn({1024, 235});
  time_it(c, "normaliser sums, 1024 envs (every env step)", 8.0 * (2 * 235 + 1),
          [&] { update_normalizer(c, policy, obs); });
  time_it(c, "stop agreement (every env step)", 4, [&] { c.any(false); });
  time_it(c, "fingerprint + check (every iteration)", 16,
          [&] { require_identical(c, fingerprint(*policy), "the parameters"); });
  c.barrier();
}

}  // namespace

int main(int argc, char** argv) {
  const int ranks = argc > 1 ? std::atoi(argv[1]) : 2;
  const uint16_t port = dppo::free_local_port();
  std::vector<pid_t> children;
  for (int r = 1; r < ranks; ++r) {
    const pid_t pid = fork();
    if (pid == 0) {
      run_rank(r, ranks, port);
      _exit(0);
    }
    children.push_back(pid);
  }
  run_rank(0, ranks, port);
  int failed = 0;
  for (const pid_t pid : children) {
    int status = 0;
    waitpid(pid, &status, 0);
    failed |= !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  return failed;
}
