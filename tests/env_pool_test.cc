// The batched env machinery under the runner: EnvPool's auto-reset and final observations, the
// thread pool's hand-out, and the observation normaliser.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <atomic>
#include <mutex>

#include "dppo/env/thread_pool.h"
#include "dppo/env/vec_env.h"
#include "dppo/nn/networks.h"

namespace dppo {
namespace {

// Env i's episodes last 2 + i steps: even envs terminate, odd envs time out. The observation is
// [steps into the episode, episodes started]; the reward is the step number.
class CountingEnv final : public Env {
 public:
  explicit CountingEnv(int index) : length_(2 + index), terminates_(index % 2 == 0) {}
  void reset(Rng&) override {
    steps_ = 0;
    ++episodes_;
  }
  StepResult step(const float*, Rng&) override {
    ++steps_;
    const bool end = steps_ == length_;
    return {static_cast<float>(steps_), end && terminates_, end && !terminates_};
  }
  void observe(float* obs) const override {
    obs[0] = static_cast<float>(steps_);
    obs[1] = static_cast<float>(episodes_);
  }
  void episode_metrics(double* out) const override { out[0] = 10.0 * steps_; }

 private:
  int length_, steps_ = 0, episodes_ = 0;
  bool terminates_;
};

TEST(EnvPool, EndedEpisodesResetAtOnceAndKeepTheirFinalObservation) {
  const int n = 3;
  EnvPool pool(
      {2, 1, -1, {"ten_times_length"}},
      [i = 0]() mutable { return std::make_unique<CountingEnv>(i++); }, n, 2);
  pool.reset(7);
  const std::vector<float> actions(n, 0.f);
  std::vector<EpisodeRecord> finished;
  for (int t = 1; t <= 4; ++t) {
    pool.step(actions);
    for (auto& e : pool.take_finished_episodes()) finished.push_back(std::move(e));
    for (int i = 0; i < n; ++i) {
      const int length = 2 + i;
      const bool ended = t % length == 0;
      const float* obs = pool.obs().data() + 2 * i;
      // after an end the observation is the next episode's first
      EXPECT_EQ(obs[0], ended ? 0.f : static_cast<float>(t % length)) << i << " at " << t;
      EXPECT_EQ(obs[1], 1.f + t / length) << i << " at " << t;
      EXPECT_EQ(pool.terminated()[i], ended && i % 2 == 0);
      EXPECT_EQ(pool.timed_out()[i], ended && i % 2 == 1);
      if (ended) {
        EXPECT_EQ(pool.final_obs()[2 * i], static_cast<float>(length));
      }
      EXPECT_EQ(pool.rewards()[i], static_cast<float>(t % length == 0 ? length : t % length));
    }
  }
  // env 0 ended at steps 2 and 4, env 1 at 3, env 2 at 4: records in env order per step
  ASSERT_EQ(finished.size(), 4u);
  EXPECT_EQ(finished[0].env, 0);
  EXPECT_EQ(finished[1].env, 1);
  EXPECT_TRUE(finished[1].timed_out);
  EXPECT_FALSE(finished[1].terminated);
  EXPECT_EQ(finished[1].length, 3);
  EXPECT_DOUBLE_EQ(finished[1].episode_return, 1 + 2 + 3);
  EXPECT_DOUBLE_EQ(finished[1].metrics[0], 30.0);
  EXPECT_EQ(finished[3].env, 2);
  EXPECT_DOUBLE_EQ(finished[3].episode_return, 1 + 2 + 3 + 4);
  EXPECT_THROW(pool.step(std::vector<float>(n + 1)), std::invalid_argument);
}

TEST(ThreadPool, EveryIndexIsVisitedExactlyOnce) {
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    for (int n : {0, 1, 5, 64, 1000}) {
      std::vector<std::atomic<int>> visits(n);
      std::mutex mutex;
      int blocks = 0;
      pool.parallel_for(n, [&](int begin, int end) {
        EXPECT_LT(begin, end);
        for (int i = begin; i < end; ++i) ++visits[i];
        std::lock_guard<std::mutex> lock(mutex);
        ++blocks;
      });
      for (int i = 0; i < n; ++i) ASSERT_EQ(visits[i].load(), 1) << n << " " << i;
      if (n > 0) {
        EXPECT_GE(blocks, 1);
      }
    }
  }
}

TEST(Normalizer, ChunkedUpdatesGiveTheWholeBatchsMeanAndVariance) {
  torch::manual_seed(1);
  const auto data = torch::randn({300, 4}) * torch::tensor({1.f, 2.f, 0.5f, 10.f}) + 3;
  EmpiricalNormalizer normalizer(4, 0.0);
  const std::vector<int64_t> bounds = {0, 7, 107, 250, 300};  // chunks of unequal size
  for (size_t k = 0; k + 1 < bounds.size(); ++k) {
    normalizer->update(data.slice(0, bounds[k], bounds[k + 1]));
  }
  EXPECT_EQ(normalizer->count(), 300);
  EXPECT_TRUE(torch::allclose(normalizer->mean(), data.mean(0), 1e-4, 1e-4));
  EXPECT_TRUE(torch::allclose(normalizer->var(), data.var(0, false), 1e-3, 1e-3));
  const auto normalized = normalizer->forward(data);
  EXPECT_TRUE(torch::allclose(normalized.mean(0), torch::zeros({4}), 1e-4, 1e-4));
  EXPECT_TRUE(torch::allclose(normalized.std(0, false), torch::ones({4}), 1e-3, 1e-3));
}

}  // namespace
}  // namespace dppo
