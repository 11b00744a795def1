// A 50 Hz control loop driving an exported dppo policy with the dependency-free runtime.
//   dppo export --run runs/wang --format runtime --out policy.bin
//   build/examples/runtime_control_loop policy.bin [beta]
// policy.metadata() is the export's JSON: joint order, default pose, action scale, PD gains,
// control rate and observation layout. Only the C++ standard library and
// dppo/runtime/policy_runtime.h are needed: copy that header into the robot's code base.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "dppo/runtime/policy_runtime.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s POLICY.bin [beta]\n", argv[0]);
    return 2;
  }
  try {
    auto policy = dppo::runtime::Policy::load(argv[1]);
    const float beta = argc > 2 ? std::strtof(argv[2], nullptr) : 0.0f;
    if (!std::isfinite(beta) || !policy.in_beta_range(beta)) {  // outside: the policy extrapolates
      std::fprintf(stderr, "error: beta %s is outside the trained range [%g, %g]\n",
                   argc > 2 ? argv[2] : "0", policy.beta_min(), policy.beta_max());
      return 1;
    }
    std::vector<float> obs(policy.num_inputs(), 0.0f), action(policy.num_actions());
    std::printf("policy: %u inputs + beta, %u actions; beta = %.2f\n", policy.num_inputs(),
                policy.num_actions(), beta);
    auto next = std::chrono::steady_clock::now();
    for (int tick = 0; tick < 5; ++tick) {
      // a robot would fill obs from its sensors here; the operator may change beta at any tick
      policy.act(obs.data(), beta, action.data());
      std::printf("tick %d: action[0] = %+.4f\n", tick, action[0]);
      next += std::chrono::milliseconds(20);
      std::this_thread::sleep_until(next);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
