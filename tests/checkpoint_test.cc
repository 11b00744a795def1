#include "dppo/runner/checkpoint.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>

#include "dppo/algo/ppo.h"

namespace dppo {
namespace {

std::filesystem::path temp_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("dppo_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Checkpoint, RoundTripGivesIdenticalActionsValuesAndState) {
  torch::manual_seed(0);
  TrainConfig config;
  config.critic.num_quantiles = 9;
  const PolicyShape shape = PolicyShape{3, 2, 2, config.critic.outputs()};
  ActorCritic policy(shape, config.policy);
  policy->update_normalizer(torch::randn({64, 3}) * 3 + 1);
  Ppo ppo(policy, config.ppo, config.critic, config.risk.metric, 1, 2, 42);
  ppo.set_learning_rate(3e-4);
  // one act, so that the generator has moved from its seed
  ppo.act(torch::randn({1, 3}));
  const auto dir = temp_dir("roundtrip");
  save_checkpoint(dir / "c.pt", config, ppo, {17, 1000, 2.5, {3, 1, 4}});
  EXPECT_FALSE(std::filesystem::exists(dir / "c.pt.tmp"));

  auto loaded = load_policy(dir / "c.pt");
  const auto obs = torch::randn({5, 3});
  torch::NoGradGuard no_grad;
  EXPECT_TRUE(torch::equal(loaded.policy->action_mean(loaded.policy->normalize(obs)),
                           policy->action_mean(policy->normalize(obs))));
  EXPECT_TRUE(torch::equal(loaded.policy->critic_values(obs), policy->critic_values(obs)));
  EXPECT_TRUE(torch::equal(loaded.policy->actor->std(), policy->actor->std()));
  EXPECT_EQ(loaded.state.iteration, 17);
  EXPECT_EQ(loaded.state.total_steps, 1000);
  EXPECT_EQ(loaded.config.critic.num_quantiles, 9);

  // restoring continues the random stream and the schedule where they were saved: the next
  // sampled actions are the same
  ActorCritic other(shape, config.policy);
  Ppo other_ppo(other, config.ppo, config.critic, config.risk.metric, 1, 2, 7);
  const auto state = restore_checkpoint(dir / "c.pt", other_ppo);
  EXPECT_EQ(state.iteration, 17);
  EXPECT_DOUBLE_EQ(other_ppo.learning_rate(), 3e-4);
  EXPECT_EQ(state.env_state, (std::vector<int64_t>{3, 1, 4}));
  const auto raw = torch::randn({1, 3});
  EXPECT_TRUE(torch::equal(ppo.act(raw), other_ppo.act(raw)));
  EXPECT_TRUE(torch::equal(other->normalizer->mean(), policy->normalizer->mean()));
}

TEST(Checkpoint, BrokenFilesGiveClearErrors) {
  const auto dir = temp_dir("broken");
  EXPECT_THROW(load_policy(dir / "missing.pt"), std::runtime_error);
  std::ofstream(dir / "garbage.pt") << "not a checkpoint";
  try {
    load_policy(dir / "garbage.pt");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.pt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dppo
