#include "dppo/algo/replay_buffer.h"

#include <algorithm>
#include <stdexcept>

namespace dppo {

namespace {

Transitions allocate(int64_t rows, int64_t num_obs, int64_t num_actions) {
  return {torch::empty({rows, num_obs}), torch::empty({rows, num_actions}), torch::empty({rows}),
          torch::empty({rows}), torch::empty({rows, num_obs})};
}

}  // namespace

ReplayBuffer::ReplayBuffer(int64_t capacity, int64_t num_obs, int64_t num_actions)
    : capacity_(capacity), rows_(allocate(capacity, num_obs, num_actions)) {
  if (capacity < 1) throw std::invalid_argument("ReplayBuffer: capacity must be positive");
}

int64_t ReplayBuffer::bytes() const {
  int64_t total = 0;
  for (const auto* t :
       {&rows_.obs, &rows_.actions, &rows_.rewards, &rows_.terminated, &rows_.next_obs}) {
    total += t->numel() * static_cast<int64_t>(t->element_size());
  }
  return total;
}

void ReplayBuffer::write_rows(const Transitions& batch, int64_t from, int64_t count, int64_t at) {
  rows_.obs.narrow(0, at, count).copy_(batch.obs.narrow(0, from, count));
  rows_.actions.narrow(0, at, count).copy_(batch.actions.narrow(0, from, count));
  rows_.rewards.narrow(0, at, count).copy_(batch.rewards.narrow(0, from, count));
  rows_.terminated.narrow(0, at, count).copy_(batch.terminated.narrow(0, from, count));
  rows_.next_obs.narrow(0, at, count).copy_(batch.next_obs.narrow(0, from, count));
}

void ReplayBuffer::add(const Transitions& batch) {
  int64_t n = batch.obs.size(0);
  int64_t from = 0;
  if (n > capacity_) from = n - capacity_, n = capacity_;  // only the newest fit
  while (n > 0) {
    const int64_t count = std::min(n, capacity_ - next_);
    write_rows(batch, from, count, next_);
    next_ = (next_ + count) % capacity_;
    size_ = std::min(capacity_, size_ + count);
    from += count;
    n -= count;
  }
}

const Transitions& ReplayBuffer::sample(int64_t count, torch::Generator& generator) {
  if (size_ == 0) throw std::logic_error("ReplayBuffer::sample: the buffer is empty");
  if (!index_.defined() || index_.size(0) != count) {
    index_ = torch::empty({count}, torch::kLong);
    sampled_ = allocate(count, rows_.obs.size(1), rows_.actions.size(1));
  }
  index_.random_(0, size_, generator);
  torch::index_select_out(sampled_.obs, rows_.obs, 0, index_);
  torch::index_select_out(sampled_.actions, rows_.actions, 0, index_);
  torch::index_select_out(sampled_.rewards, rows_.rewards, 0, index_);
  torch::index_select_out(sampled_.terminated, rows_.terminated, 0, index_);
  torch::index_select_out(sampled_.next_obs, rows_.next_obs, 0, index_);
  return sampled_;
}

}  // namespace dppo
