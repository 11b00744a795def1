// What the runner asks of a learning algorithm (rsl_rl's split): it acts on the envs'
// observations, records every env step in its own storage and updates from it; it saves and
// restores its own state. The runner only moves data between the envs and the algorithm, logs
// and checkpoints. A new algorithm implements this interface (see CONTRIBUTING.md).
#pragma once

#include <torch/torch.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dppo/nn/actor_critic.h"

namespace dppo {

// The envs' answer to the last actions, over E envs (views, valid during the call).
struct EnvStep {
  torch::Tensor rewards;     // [E]
  torch::Tensor terminated;  // [E] 1 = ended in a terminal state
  torch::Tensor timed_out;   // [E] 1 = cut by its time limit (to be bootstrapped)
  torch::Tensor final_obs;   // [E, O] raw last observation of the episodes that ended
};

// An update met a non-finite loss, gradient or parameter: it names the term. The update stops
// before applying the bad step, so nothing non-finite reaches a checkpoint.
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws NumericalError naming the first parameter of `module` (key prefixed by `prefix`) that
// holds a non-finite value.
void require_finite_parameters(const torch::nn::Module& module, const std::string& prefix = "");

// A checkpoint entry that LibTorch would adopt without a word but that does not fit the module.
struct ContentError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Loads `module` from the sub-archive `key` of `archive` (written by the module's save()).
// LibTorch takes a stored tensor of any shape in place of a parameter; this throws ContentError
// naming the entry for a shape or dtype that differs from the module's, or a non-finite value.
void load_module_checked(torch::serialize::InputArchive& archive, const std::string& key,
                         torch::nn::Module& module);

// Named scalars of one update, logged in this order.
using UpdateStats = std::vector<std::pair<std::string, double>>;
double stat(const UpdateStats& stats, const std::string& name);  // NaN where absent

class Algorithm {
 public:
  virtual ~Algorithm() = default;

  // Actions [E, A] (sampled, for training) for the raw observations [E, O] of the current step.
  virtual torch::Tensor act(const torch::Tensor& raw_obs) = 0;
  // What the envs returned for the actions of the last act().
  virtual void process_env_step(const EnvStep& step) = 0;
  // Learns from what was recorded since the last update; raw_obs [E, O] are the envs' current
  // observations (to bootstrap from).
  virtual UpdateStats update(const torch::Tensor& raw_obs) = 0;

  // The policy that eval, export and play use.
  virtual ActorCritic& policy() = 0;
  // Everything a resumed run needs (networks, optimisers, random generator, schedules), under
  // top-level keys of a checkpoint archive.
  virtual void save(torch::serialize::OutputArchive& archive) const = 0;
  virtual void load(torch::serialize::InputArchive& archive) = 0;
  // A new seed for the random generator (action noise, sampling): a resumed rank > 0 draws its
  // own stream, not rank 0's saved one.
  virtual void reseed(uint64_t seed) = 0;
  // What a user should know at the start of a run (e.g. the replay buffer's memory); "" = nothing.
  virtual std::string summary() const { return ""; }
};

}  // namespace dppo
