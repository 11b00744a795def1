#include "dppo/runner/checkpoint.h"

#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>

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
  const PolicyShape shape = policy_shape(config, 3, 2, 2);
  ActorCritic policy(shape, config.policy);
  policy->update_normalizer(torch::randn({64, 3}) * 3 + 1);
  torch::optim::Adam adam(policy->parameters(), 1e-3);
  // one optimiser step, so that Adam has state to save
  policy->critic_values(torch::randn({4, 3})).sum().backward();
  adam.step();
  auto generator = at::make_generator<at::CPUGeneratorImpl>(42);
  const auto dir = temp_dir("roundtrip");
  save_checkpoint(dir / "c.pt", config, policy, adam, generator, {17, 1000, 2.5, 3e-4, {3, 1, 4}});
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

  // restoring continues the random stream where it was saved
  ActorCritic other(shape, config.policy);
  torch::optim::Adam other_adam(other->parameters(), 1e-3);
  auto other_generator = at::make_generator<at::CPUGeneratorImpl>(7);
  const auto state = restore_checkpoint(dir / "c.pt", other, other_adam, other_generator);
  EXPECT_EQ(state.iteration, 17);
  EXPECT_DOUBLE_EQ(state.learning_rate, 3e-4);
  EXPECT_EQ(state.env_state, (std::vector<int64_t>{3, 1, 4}));
  EXPECT_TRUE(torch::equal(torch::rand({4}, generator), torch::rand({4}, other_generator)));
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
