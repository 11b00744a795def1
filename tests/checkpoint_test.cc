#include "dppo/checkpoint/checkpoint.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "dppo/algo/ppo.h"
#include "dppo/config/config_file.h"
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

// A fine-tune in which the critic now sees beta starts as exactly the saved policy: the same
// actions, normaliser and values, whatever beta is; the runner's state carries over, the
// optimiser's schedule does not.
TEST(Checkpoint, StartingFromAnotherRunWidensTheCriticByAZeroBetaWeight) {
  torch::manual_seed(1);
  TrainConfig config;
  config.critic.num_quantiles = 5;
  const PolicyShape shape{4, 2, 1, config.critic.outputs()};
  ActorCritic policy(shape, config.policy);
  policy->update_normalizer(torch::randn({64, 4}) * 2 - 1);
  Ppo ppo(policy, config.ppo, config.critic, config.risk.metric, 1, 2, 42);
  ppo.set_learning_rate(3e-4);
  const auto dir = temp_dir("start_from");
  save_checkpoint(dir / "c.pt", config, ppo, {17, 1000, 2.5, {3, 1, 4}});

  TrainConfig sees = config;
  sees.policy.critic_sees_beta = true;
  ActorCritic widened(shape, sees.policy);
  Ppo fine_tune(widened, sees.ppo, sees.critic, sees.risk.metric, 1, 2, 7);
  const auto state =
      start_from_checkpoint(read_regular_file(dir / "c.pt"), dir / "c.pt", fine_tune);
  EXPECT_EQ(state.iteration, 17);
  EXPECT_EQ(state.total_steps, 1000);
  EXPECT_EQ(state.env_state, (std::vector<int64_t>{3, 1, 4}));
  EXPECT_DOUBLE_EQ(fine_tune.learning_rate(), sees.ppo.learning_rate);

  torch::NoGradGuard no_grad;
  ASSERT_EQ(widened->critic_columns().numel(), 4);
  auto obs = torch::randn({6, 4});
  EXPECT_TRUE(torch::equal(widened->normalize(obs), policy->normalize(obs)));
  EXPECT_TRUE(torch::equal(widened->deterministic_action(obs), policy->deterministic_action(obs)));
  for (double beta : {-1.5, 0.0, 2.0}) {
    obs.select(1, 1).fill_(beta);
    EXPECT_TRUE(torch::allclose(widened->critic_values(obs), policy->critic_values(obs)))
        << "beta " << beta;
  }
  // the widened critic does read beta: a weight on its column changes the values
  widened->critic->named_parameters()[0].value().select(1, 1).fill_(0.5);
  EXPECT_FALSE(torch::allclose(widened->critic_values(obs), policy->critic_values(obs)));

  // any other difference is an error naming the checkpoint and the tensor
  TrainConfig wider = config;
  wider.policy.critic_hidden = {7};
  ActorCritic other(shape, wider.policy);
  Ppo other_ppo(other, wider.ppo, wider.critic, wider.risk.metric, 1, 2, 7);
  try {
    start_from_checkpoint(read_regular_file(dir / "c.pt"), dir / "c.pt", other_ppo);
    ADD_FAILURE() << "a critic of another width was adopted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("c.pt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("critic.0.weight"), std::string::npos) << e.what();
  }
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
  for (int trial = 0; trial < 300; ++trial) {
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

TEST(Checkpoint, UnsealedLegacyFilesAreRefused) {
  const auto dir = temp_dir("legacy");
  const std::string good = checkpoint_bytes(dir / "good.pt");
  write_file_atomically(dir / "legacy.pt", unseal(good, dir / "good.pt"));
  EXPECT_NE(load_error(dir / "legacy.pt").find("unsealed checkpoint"), std::string::npos)
      << load_error(dir / "legacy.pt");
}

TEST(Checkpoint, SpecialFilesAreRefusedBeforeOpening) {
  const auto dir = temp_dir("special");
  EXPECT_NE(load_error(dir).find("is a directory"), std::string::npos) << load_error(dir);
  ASSERT_EQ(mkfifo((dir / "fifo.pt").c_str(), 0600), 0);
  EXPECT_NE(load_error(dir / "fifo.pt").find("not a regular file"), std::string::npos);
  EXPECT_NE(load_error("/dev/zero").find("not a regular file"), std::string::npos);
}

// A sealed checkpoint with the entries save_checkpoint writes for load_policy, except those in
// `replaced`, which `replace` writes instead: content a seal vouches for but that does not fit.
void write_sealed(const std::filesystem::path& path, const std::set<std::string>& replaced,
                  const std::function<void(torch::serialize::OutputArchive&)>& replace) {
  TrainConfig config;
  config.critic.num_quantiles = 4;
  config.policy.actor_hidden = config.policy.critic_hidden = {8};
  ActorCritic policy(PolicyShape{3, 2, 2, config.critic.outputs()}, config.policy);
  torch::serialize::OutputArchive archive, policy_archive;
  policy->save(policy_archive);
  const auto put = [&](const std::string& key, auto&& value) {
    if (!replaced.count(key)) archive.write(key, value);
  };
  put("format_version", torch::tensor(int64_t{1}));
  put("config", c10::IValue(to_toml(config)));
  put("shape", torch::tensor({3, 2, 2, config.critic.outputs()}, torch::kLong));
  put("action_limit", torch::tensor(0.0, torch::kFloat64));
  put("policy", policy_archive);
  put("iteration", torch::tensor(int64_t{5}));
  put("total_steps", torch::tensor(int64_t{100}));
  put("elapsed_seconds", torch::tensor(1.0, torch::kFloat64));
  put("env_state", torch::tensor(at::ArrayRef<int64_t>({1, 2}), torch::kLong).clone());
  replace(archive);
  std::ostringstream bytes;
  archive.save_to(bytes);
  write_file_atomically(path, seal(bytes.str()));
}

TEST(Checkpoint, SealedContentThatDoesNotFitIsRejectedNamingTheEntry) {
  const auto dir = temp_dir("content");
  const auto file = dir / "c.pt";
  write_sealed(file, {}, [](auto&) {});
  ASSERT_EQ(load_policy(file).state.iteration, 5) << "the unchanged content loads";
  // LibTorch would adopt a parameter of another shape, or NaN, without a word
  TrainConfig wide;
  wide.critic.num_quantiles = 4;
  wide.policy.actor_hidden = wide.policy.critic_hidden = {16};
  ActorCritic other(PolicyShape{3, 2, 2, wide.critic.outputs()}, wide.policy);
  write_sealed(file, {"policy"}, [&](auto& archive) {
    torch::serialize::OutputArchive policy_archive;
    other->save(policy_archive);
    archive.write("policy", policy_archive);
  });
  EXPECT_NE(load_error(file).find("c.pt: checkpoint content does not fit: policy."),
            std::string::npos)
      << load_error(file);
  EXPECT_NE(load_error(file).find("the config makes it [8, 3]"), std::string::npos);
  write_sealed(file, {"shape"}, [](auto& a) { a.write("shape", torch::tensor({3, 2})); });
  EXPECT_NE(load_error(file).find("'shape' is not 4 integers"), std::string::npos);
  write_sealed(file, {"iteration"}, [](auto&) {});
  EXPECT_NE(load_error(file).find("c.pt: unreadable checkpoint content"), std::string::npos)
      << load_error(file);
}

// Every entry replaced by a value of the wrong kind: a clear error naming the file (or a load,
// where the value still makes sense), never a crash or a LibTorch backtrace.
TEST(Checkpoint, EveryEntryOfTheWrongKindGivesAClearError) {
  const auto dir = temp_dir("kinds");
  const auto file = dir / "c.pt";
  const std::vector<std::string> keys = {"format_version", "config",          "shape",
                                         "action_limit",   "policy",          "iteration",
                                         "total_steps",    "elapsed_seconds", "env_state"};
  const std::vector<std::function<void(torch::serialize::OutputArchive&, const std::string&)>>
      wrong = {
          [](auto& a, const auto& k) {
            a.write(k, torch::full({2, 3}, NAN));
          },
          [](auto& a, const auto& k) { a.write(k, torch::tensor(int64_t{-7})); },
          [](auto& a, const auto& k) { a.write(k, torch::empty({0})); },
          [](auto& a, const auto& k) { a.write(k, c10::IValue(std::string("text"))); },
          [](auto& a, const auto& k) {
            torch::serialize::OutputArchive empty;
            a.write(k, empty);
          },
      };
  for (const auto& key : keys) {
    for (size_t w = 0; w < wrong.size(); ++w) {
      write_sealed(file, {key}, [&](auto& a) { wrong[w](a, key); });
      const std::string error = load_error(file);
      if (error.empty()) continue;  // e.g. an env_state it can read
      EXPECT_NE(error.find("c.pt"), std::string::npos) << key << " / " << w << ": " << error;
      EXPECT_EQ(error.find("Exception raised from"), std::string::npos) << error;
    }
  }
}

}  // namespace
}  // namespace dppo
