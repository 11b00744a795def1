// Data-parallel training over c10d Gloo on loopback, in one process: the collectives and N ranks
// x E envs learning as one rank of N x E envs (real multi-process runs: distributed_runs_test.cc).
#include <gtest/gtest.h>
#include <signal.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include "dppo/algo/ppo.h"
#include "dppo/checkpoint/checkpoint.h"
#include "dppo/config/train_config.h"
#include "dppo/distributed/collective.h"
#include "dppo/distributed/data_parallel.h"
#include "support/cli_run.h"

namespace dppo {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

// loopback whatever the host name resolves to (the ranks of these tests, and the `dppo`
// processes they start, inherit it)
const bool kOnLoopback = setenv("GLOO_SOCKET_IFNAME", "lo", 0) == 0;

// Runs body(collective) on `ranks` threads, each a rank of one loopback world.
void on_ranks(int ranks, const std::function<void(Collective&)>& body,
              milliseconds timeout = milliseconds(20000)) {
  const uint16_t port = free_local_port();
  std::vector<std::future<void>> done;
  for (int r = 0; r < ranks; ++r) {
    done.push_back(std::async(std::launch::async, [=] {
      Collective collective(World{r, ranks, r, "127.0.0.1", port}, timeout);
      body(collective);
      collective.barrier();
    }));
  }
  for (auto& d : done) d.get();
}

TEST(Distributed, WorldIsReadLikeTorchrunsAndBadValuesAreNamed) {
  ASSERT_TRUE(kOnLoopback);
  std::map<std::string, std::string> env;
  const auto get = [&](const char* name) {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  EXPECT_TRUE(world_from_environment(get).alone());
  env = {{"RANK", "1"}, {"WORLD_SIZE", "2"}, {"MASTER_ADDR", "10.0.0.1"}, {"MASTER_PORT", "29400"}};
  const World w = world_from_environment(get);
  EXPECT_EQ(w.rank, 1);
  EXPECT_EQ(w.size, 2);
  EXPECT_EQ(w.local_rank, 1);
  EXPECT_EQ(w.master_addr, "10.0.0.1");
  EXPECT_EQ(w.master_port, 29400);
  const auto error_of = [&](std::map<std::string, std::string> e) {
    env = std::move(e);
    try {
      world_from_environment(get);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of({{"RANK", "2"}, {"WORLD_SIZE", "2"}}),
            "RANK='2': expected an integer in [0, WORLD_SIZE)");
  EXPECT_EQ(error_of({{"RANK", "0"}, {"WORLD_SIZE", "two"}}),
            "WORLD_SIZE='two': expected the number of processes (1 or more)");
  EXPECT_NE(error_of({{"RANK", "0"}}).find("WORLD_SIZE is not set"), std::string::npos);
  EXPECT_NE(error_of({{"RANK", "0"}, {"WORLD_SIZE", "2"}, {"MASTER_PORT", "1"}})
                .find("MASTER_ADDR is not set"),
            std::string::npos);
  EXPECT_EQ(
      error_of({{"RANK", "0"}, {"WORLD_SIZE", "2"}, {"MASTER_ADDR", "h"}, {"MASTER_PORT", "0"}}),
      "MASTER_PORT='0': expected a TCP port (1-65535)");
  EXPECT_EQ(rank_seed(7, 0), 7u);
  EXPECT_NE(rank_seed(7, 1), rank_seed(7, 2));
}

TEST(Distributed, CollectivesCombineEveryRanksValues) {
  on_ranks(3, [](Collective& c) {
    auto x = torch::full({2, 2}, static_cast<float>(c.rank() + 1));
    auto y = torch::tensor({static_cast<float>(c.rank())});
    c.sum({x, y});
    EXPECT_TRUE(torch::equal(x, torch::full({2, 2}, 6.0f)));
    EXPECT_EQ(y.item<float>(), 3.0f);
    auto m = torch::tensor({static_cast<int64_t>(10 * c.rank()), int64_t{-c.rank()}});
    c.max({m});
    EXPECT_EQ(m[0].item<int64_t>(), 20);
    EXPECT_EQ(m[1].item<int64_t>(), 0);
    const std::string text = c.broadcast(c.rank() == 1 ? std::string("from one\0x", 10) : "", 1);
    EXPECT_EQ(text, std::string("from one\0x", 10));
    EXPECT_TRUE(c.any(c.rank() == 2));
    EXPECT_FALSE(c.any(false));
    require_identical(c, 42, "the answers");
    EXPECT_THROW(require_identical(c, c.rank() == 0 ? 1 : 2, "the parameters"), RankLost);
  });
}

TEST(Distributed, ARankThatNeverJoinsIsNamedWithinTheTimeout) {
  const auto start = std::chrono::steady_clock::now();
  try {
    Collective alone_of_two(World{0, 2, 0, "127.0.0.1", free_local_port()}, milliseconds(2000));
    FAIL() << "joined a world of 2 alone";
  } catch (const RankLost& e) {
    EXPECT_NE(std::string(e.what()).find("rank 1 never joined"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(15));
}

// A full rollout of `envs` envs on `policy`, with terminations and timeouts.
Rollout random_rollout(ActorCritic& policy, int64_t steps, int64_t envs) {
  torch::NoGradGuard no_grad;
  const auto& shape = policy->shape();
  Rollout r(steps, envs, shape);
  r.obs = torch::randn({steps, envs, shape.num_obs});
  r.means = policy->actor->mean(r.obs);
  r.action_std = policy->actor->std().detach().clone();
  r.actions = r.means + r.action_std * torch::randn(r.means.sizes());
  r.log_probs = policy->actor->log_prob(r.means, r.actions);
  r.values = policy->critic_values(r.obs.reshape({-1, shape.num_obs})).reshape({steps, envs, -1});
  r.beta = torch::zeros({steps, envs});
  r.rewards = torch::randn({steps, envs});
  r.terminated = (torch::rand({steps, envs}) < 0.1).to(torch::kFloat);
  r.timed_out = (torch::rand({steps, envs}) < 0.1).to(torch::kFloat) * (1 - r.terminated);
  r.at_timeout = torch::randn(r.values.sizes());
  r.last_values = torch::randn({envs, r.values.size(2)});
  return r;
}

// The envs [from, from + count) of a rollout.
Rollout envs_of(const Rollout& all, int64_t from, int64_t count, const PolicyShape& shape) {
  Rollout r(all.steps(), count, shape);
  const auto part = [&](const torch::Tensor& t, int dim) {
    return t.narrow(dim, from, count).contiguous();
  };
  r.obs = part(all.obs, 1);
  r.means = part(all.means, 1);
  r.actions = part(all.actions, 1);
  r.log_probs = part(all.log_probs, 1);
  r.values = part(all.values, 1);
  r.beta = part(all.beta, 1);
  r.rewards = part(all.rewards, 1);
  r.terminated = part(all.terminated, 1);
  r.timed_out = part(all.timed_out, 1);
  r.at_timeout = part(all.at_timeout, 1);
  r.last_values = part(all.last_values, 0);
  r.action_std = all.action_std;
  return r;
}

TEST(Distributed, TwoRanksOfEEnvsUpdateAsOneRankOf2E) {
  TrainConfig config;
  config.critic.kind = CriticKind::kExpected;
  config.ppo.epochs = 3;
  config.ppo.minibatches = 1;    // each rank's minibatch is its half of the one-rank minibatch
  config.ppo.desired_kl = 1e-4;  // the adaptive rate moves: the KL must be the ranks' mean
  config.policy.actor_hidden = config.policy.critic_hidden = {16};
  const PolicyShape shape{5, 2, -1, 1};
  const auto fresh_policy = [&] {
    torch::manual_seed(3);
    return ActorCritic(shape, config.policy);
  };
  const int64_t steps = 6, envs = 8;
  auto one_policy = fresh_policy();
  torch::manual_seed(11);
  const Rollout all = random_rollout(one_policy, steps, 2 * envs);
  Ppo one(one_policy, config.ppo, config.critic, config.risk.metric, 2 * envs, steps, 1);
  Rollout whole = all;
  auto generator = at::make_generator<at::CPUGeneratorImpl>(5);
  one.compute_targets(whole, generator);
  one.optimize(whole, generator);

  std::vector<ActorCritic> rank_policies{fresh_policy(), fresh_policy()};
  std::vector<double> rates(2);
  on_ranks(2, [&](Collective& c) {
    auto shared = std::shared_ptr<Collective>(&c, [](Collective*) {});
    Ppo ppo(rank_policies[c.rank()], config.ppo, config.critic, config.risk.metric, envs, steps,
            rank_seed(1, c.rank()), shared);
    Rollout half = envs_of(all, c.rank() * envs, envs, shape);
    auto g = at::make_generator<at::CPUGeneratorImpl>(rank_seed(5, c.rank()));
    ppo.compute_targets(half, g);
    ppo.optimize(half, g);
    rates[c.rank()] = ppo.learning_rate();
    require_identical(c, fingerprint(*rank_policies[c.rank()]), "the parameters");
  });
  EXPECT_NE(one.learning_rate(), config.ppo.learning_rate);
  EXPECT_EQ(rates[0], one.learning_rate());
  EXPECT_EQ(rates[1], one.learning_rate());
  EXPECT_EQ(fingerprint(*rank_policies[0]), fingerprint(*rank_policies[1]));
  const auto a = one_policy->parameters(), b = rank_policies[0]->parameters();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(torch::allclose(a[i], b[i], 1e-4, 1e-5)) << "parameter " << i;
  }
  // and the parameters moved: the comparison is not of two untouched copies
  EXPECT_FALSE(torch::allclose(a[0], fresh_policy()->parameters()[0]));
}

TEST(Distributed, TheObservationNormaliserSeesEveryRanksObservations) {
  PolicyConfig config;
  const PolicyShape shape{4, 2, -1, 1};
  torch::manual_seed(2);
  const auto first = torch::randn({10, 4}) * 3 + 1, second = torch::randn({10, 4}) - 2;
  ActorCritic one(shape, config);
  one->update_normalizer(first);
  one->update_normalizer(second);
  std::vector<ActorCritic> ranks{ActorCritic(shape, config), ActorCritic(shape, config)};
  on_ranks(2, [&](Collective& c) {
    for (const auto& batch : {first, second}) {
      update_normalizer(c, ranks[c.rank()], batch.narrow(0, 5 * c.rank(), 5));
    }
  });
  for (auto& r : ranks) {
    EXPECT_EQ(r->normalizer->count(), 20);
    EXPECT_TRUE(torch::allclose(r->normalizer->mean(), one->normalizer->mean(), 1e-5, 1e-5));
    EXPECT_TRUE(torch::allclose(r->normalizer->var(), one->normalizer->var(), 1e-4, 1e-5));
  }
}

}  // namespace
}  // namespace dppo
