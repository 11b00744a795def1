// The off-policy algorithms' memory: a preallocated ring of transitions of the vectorised envs.
// Each env step adds one row per env; when full, the oldest rows are overwritten. Sampling draws
// rows uniformly (with replacement) into buffers allocated once, so a gradient step allocates
// nothing here. Observations are kept raw: they are normalised when sampled, with the
// normaliser's current statistics.
#pragma once

#include <torch/torch.h>

#include <cstdint>

namespace dppo {

// B transitions; as added and as sampled.
struct Transitions {
  torch::Tensor obs;         // [B, O] raw
  torch::Tensor actions;     // [B, A] squashed, in [-1, 1]
  torch::Tensor rewards;     // [B]
  torch::Tensor terminated;  // [B] 1 = terminal (a timeout is not: it is bootstrapped)
  torch::Tensor next_obs;    // [B, O] raw: the true last observation where an episode ended
};

class ReplayBuffer {
 public:
  ReplayBuffer(int64_t capacity, int64_t num_obs, int64_t num_actions);

  void add(const Transitions& batch);
  // `count` rows drawn uniformly from the filled ones; the tensors are reused by the next call.
  const Transitions& sample(int64_t count, torch::Generator& generator);
  void clear() { size_ = next_ = 0; }

  int64_t size() const { return size_; }
  int64_t capacity() const { return capacity_; }
  int64_t bytes() const;

 private:
  void write_rows(const Transitions& batch, int64_t from, int64_t count, int64_t at);

  int64_t capacity_;
  Transitions rows_;
  Transitions sampled_;
  torch::Tensor index_;
  int64_t size_ = 0;
  int64_t next_ = 0;  // row the next transition goes to
};

}  // namespace dppo
