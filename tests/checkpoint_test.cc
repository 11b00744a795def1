#include "dppo/runner/checkpoint.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "dppo/algo/ppo.h"
#include "dppo/util/files.h"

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
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1) << "no temp file";

  auto loaded = load_policy(dir / "c.pt");
  const auto obs = torch::randn({5, 3});
  torch::NoGradGuard no_grad;
  EXPECT_TRUE(torch::equal(loaded.policy->deterministic_action(loaded.policy->normalize(obs)),
                           policy->deterministic_action(policy->normalize(obs))));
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

// A small real checkpoint and its bytes.
std::string checkpoint_bytes(const std::filesystem::path& path) {
  torch::manual_seed(0);
  TrainConfig config;
  config.critic.num_quantiles = 4;
  config.policy.actor_hidden = config.policy.critic_hidden = {8};
  ActorCritic policy(PolicyShape{3, 2, 2, config.critic.outputs()}, config.policy);
  Ppo ppo(policy, config.ppo, config.critic, config.risk.metric, 1, 2, 42);
  save_checkpoint(path, config, ppo, {5, 100, 1.0, {}});
  return read_regular_file(path);
}

std::string load_error(const std::filesystem::path& path) {
  try {
    load_policy(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Checkpoint, EveryDamagedByteIsRejectedBeforeParsing) {
  const auto dir = temp_dir("damaged");
  const std::string good = checkpoint_bytes(dir / "good.pt");
  ASSERT_TRUE(is_sealed(good));
  std::mt19937 rng(3);
  std::uniform_int_distribution<size_t> position(0, good.size() - 1);
  std::uniform_int_distribution<int> bit(0, 7);
  for (int trial = 0; trial < 200; ++trial) {
    std::string bad = good;
    bad[position(rng)] ^= static_cast<char>(1 << bit(rng));
    write_file_atomically(dir / "bad.pt", bad);
    const std::string error = load_error(dir / "bad.pt");
    ASSERT_NE(error, "") << "a damaged checkpoint loaded (trial " << trial << ")";
    EXPECT_NE(error.find("bad.pt"), std::string::npos) << error;
  }
  // truncated, or with bytes appended: the length in the header disagrees
  write_file_atomically(dir / "short.pt", good.substr(0, good.size() / 2));
  EXPECT_NE(load_error(dir / "short.pt").find("truncated"), std::string::npos);
  write_file_atomically(dir / "long.pt", good + "x");
  EXPECT_NE(load_error(dir / "long.pt").find("damaged"), std::string::npos);
  // a checksum mismatch says so
  std::string flipped = good;
  flipped[good.size() - 10] ^= 1;
  write_file_atomically(dir / "flipped.pt", flipped);
  EXPECT_NE(load_error(dir / "flipped.pt").find("checksum mismatch"), std::string::npos);
}

TEST(Checkpoint, UnsealedLegacyFilesStillLoad) {
  const auto dir = temp_dir("legacy");
  const std::string good = checkpoint_bytes(dir / "good.pt");
  write_file_atomically(dir / "legacy.pt", unseal(good, dir / "good.pt"));
  EXPECT_EQ(load_policy(dir / "legacy.pt").state.iteration, 5);
}

TEST(Checkpoint, SpecialFilesAreRefusedBeforeOpening) {
  const auto dir = temp_dir("special");
  EXPECT_NE(load_error(dir).find("is a directory"), std::string::npos) << load_error(dir);
  ASSERT_EQ(mkfifo((dir / "fifo.pt").c_str(), 0600), 0);
  EXPECT_NE(load_error(dir / "fifo.pt").find("not a regular file"), std::string::npos);
  EXPECT_NE(load_error("/dev/zero").find("not a regular file"), std::string::npos);
}

}  // namespace
}  // namespace dppo
