// Data-parallel training over c10d Gloo on loopback: the collectives, N ranks x E envs learning
// as one rank of N x E envs, and real multi-process runs (identical parameters, a lost rank, a
// config that differs, a stop on one rank).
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

#include "support/cli_run.h"
#include "dppo/algo/ppo.h"
#include "dppo/checkpoint/checkpoint.h"
#include "dppo/config/train_config.h"
#include "dppo/distributed/collective.h"
#include "dppo/distributed/data_parallel.h"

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

// ---- real runs of `dppo train` on several processes ----

using testing::run_shell;

fs::path fresh_dir(const std::string& name) {
  const auto dir = testing::fresh_temp_dir("dppo_dist_" + name);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& p) { return testing::read_text(p); }

const std::string kTiny =
    "--task risky_bridge --threads 1 --set env.num_envs=16 --set runner.steps_per_env=8 "
    "--set critic.num_quantiles=8 --set policy.actor_hidden=[16] --set policy.critic_hidden=[16] ";

std::string train(const std::string& args) { return std::string(DPPO_CLI) + " train " + args; }

// Trains on two ranks; returns the fingerprint both printed (empty if they differ).
std::string two_rank_fingerprint(const std::string& args, const fs::path& run) {
  const auto r =
      run_shell(train("--nproc 2 " + args + "--set runner.iterations=4 --out " + run.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::regex line("rank ([01]): 4 iterations, parameters fingerprint ([0-9a-f]{16})");
  std::map<std::string, std::string> prints;
  for (std::sregex_iterator it(r.output.begin(), r.output.end(), line), end; it != end; ++it) {
    prints[(*it)[1]] = (*it)[2];
  }
  EXPECT_EQ(prints.size(), 2u) << r.output;
  EXPECT_EQ(prints["0"], prints["1"]) << r.output;
  return prints["0"] == prints["1"] ? prints["0"] : "";
}

std::string hex(uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

TEST(Distributed, TwoRanksEndWithBitIdenticalParametersAndCountBothRanksSamples) {
  const auto dir = fresh_dir("identical");
  const std::string dsac =
      "--set algorithm=dsac --set sac.learning_starts=128 --set sac.batch_size=32 "
      "--set sac.gradient_steps=4 --set sac.replay_size=10000 ";
  for (const auto& [name, args] : {std::pair{"dppo", kTiny}, std::pair{"dsac", kTiny + dsac}}) {
    SCOPED_TRACE(name);
    const auto run = dir / name;
    const std::string printed = two_rank_fingerprint(args, run);
    const auto saved = load_policy(run / "latest.pt");
    EXPECT_EQ(printed, hex(fingerprint(*saved.policy)));  // rank 0 saved what both hold
    EXPECT_EQ(saved.state.total_steps, 4 * 2 * 16 * 8);   // iterations x ranks x envs x steps
  }
}

TEST(Distributed, EveryRanksTerrainCurriculumIsKeptAndResumesOnAnyWorldSize) {
  const auto run = fresh_dir("curriculum") / "run";
  const std::string rough =
      "--task locomotion_rough --threads 1 --set env.num_envs=8 --set runner.steps_per_env=4 "
      "--set policy.actor_hidden=[16] --set policy.critic_hidden=[16] --out " +
      run.string() + " ";
  const auto levels_saved = [&] { return load_policy(run / "latest.pt").state.env_state.size(); };
  auto r = run_shell(train("--nproc 2 " + rough + "--set runner.iterations=2"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(levels_saved(), 2u * 8);  // one terrain level per env of each rank
  r = run_shell(train("--resume " + rough + "--set runner.iterations=3"));  // alone: rank 0's
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(levels_saved(), 8u);
  r = run_shell(train("--nproc 2 --resume " + rough + "--set runner.iterations=4"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(levels_saved(), 2u * 8);
}

// A launcher in the background; its output goes to `log`.
void start(const std::string& command, const fs::path& log) {
  ASSERT_EQ(std::system((command + " > " + log.string() + " 2>&1 &").c_str()), 0);
}

int pid_of_rank(const fs::path& log, int rank) {
  const std::regex line("rank " + std::to_string(rank) + ": pid ([0-9]+)");
  for (int tries = 0; tries < 200; ++tries) {
    std::smatch m;
    const std::string text = read(log);
    if (std::regex_search(text, m, line)) return std::stoi(m[1]);
    std::this_thread::sleep_for(milliseconds(50));
  }
  return -1;
}

bool wait_for(const std::function<bool()>& condition, int seconds) {
  for (int i = 0; i < seconds * 20; ++i) {
    if (condition()) return true;
    std::this_thread::sleep_for(milliseconds(50));
  }
  return false;
}

bool has_iterations(const fs::path& run, int n) {
  std::ifstream f(run / "metrics.jsonl");
  int lines = 0;
  for (std::string l; std::getline(f, l);) ++lines;
  return lines >= n;
}

// Starts a 2-rank run with a 10 s timeout, sends rank 1 `signal` after 3 iterations and returns
// the run directory once rank 0 has named the lost rank and the launcher has exited.
fs::path lose_rank_one(const std::string& name, int signal) {
  const auto dir = fresh_dir(name);
  const auto run = dir / "run", log = dir / "log";
  start("bash -c '" +
            train("--nproc 2 --timeout 10 " + kTiny + "--set runner.iterations=100000 --out " +
                  run.string()) +
            "; echo exit=$?'",
        log);
  const int victim = pid_of_rank(log, 1);
  EXPECT_GT(victim, 0) << read(log);
  EXPECT_TRUE(wait_for([&] { return has_iterations(run, 3); }, 120)) << read(log);
  const auto sent = std::chrono::steady_clock::now();
  kill(victim, signal);
  EXPECT_TRUE(wait_for([&] { return read(log).find("rank 1 is lost") != std::string::npos; }, 60))
      << read(log);
  EXPECT_LT(std::chrono::steady_clock::now() - sent, std::chrono::seconds(25));
  kill(victim, SIGKILL);  // a stopped rank is gone for good only now
  EXPECT_TRUE(wait_for([&] { return read(log).find("exit=") != std::string::npos; }, 60));
  const std::string out = read(log);
  EXPECT_EQ(out.find("exit=0"), std::string::npos) << out;
  EXPECT_NE(out.find("rank 0: the distributed run failed in an all-reduce"), std::string::npos)
      << out;
  return run;
}

TEST(Distributed, AKilledRankIsNamedByTheSurvivorAndTheRunResumesOnOtherWorldSizes) {
  const auto run = lose_rank_one("killed", SIGKILL);
  // the last complete iteration is kept and continues alone, then on two ranks again
  const auto kept = load_policy(run / "latest.pt").state.iteration;
  EXPECT_GE(kept, 3);
  auto r = run_shell(train("--resume --set runner.iterations=" + std::to_string(kept + 1) +
                           " --out " + run.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_shell(train("--nproc 2 --resume --set runner.iterations=" + std::to_string(kept + 2) +
                      " --out " + run.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(load_policy(run / "latest.pt").state.iteration, kept + 2);
}

TEST(Distributed, AHungRankIsNamedWithinTheTimeout) {
  const auto run = lose_rank_one("hung", SIGSTOP);
  EXPECT_GE(load_policy(run / "latest.pt").state.iteration, 3);
}

TEST(Distributed, ARankWhoseConfigDiffersStopsEveryRankBeforeTraining) {
  const auto dir = fresh_dir("mismatch");
  const std::string world =
      "WORLD_SIZE=2 MASTER_ADDR=127.0.0.1 MASTER_PORT=" + std::to_string(free_local_port()) + " ";
  start("bash -c '" + world + "RANK=1 " +
            train(kTiny + "--set seed=2 --timeout 20 --out " + (dir / "run1").string()) +
            "; echo exit=$?'",
        dir / "log1");
  const auto r0 =
      run_shell(world + "RANK=0 " + train(kTiny + "--timeout 20 --out " + (dir / "run0").string()));
  EXPECT_EQ(r0.exit_code, 1) << r0.output;
  EXPECT_NE(r0.output.find("another rank's config differs from rank 0's"), std::string::npos)
      << r0.output;
  ASSERT_TRUE(wait_for([&] { return read(dir / "log1").find("exit=") != std::string::npos; }, 30));
  const std::string r1 = read(dir / "log1");
  EXPECT_NE(r1.find("rank 1's config differs from rank 0's: 'seed = 2' where rank 0 has "
                    "'seed = 1'"),
            std::string::npos)
      << r1;
  EXPECT_NE(r1.find("exit=1"), std::string::npos) << r1;
  EXPECT_FALSE(fs::exists(dir / "run0" / "latest.pt"));
}

TEST(Distributed, SigtermOnOneRankStopsEveryRankKeepingTheLastIteration) {
  const auto dir = fresh_dir("sigterm");
  const auto run = dir / "run", log = dir / "log";
  start("bash -c '" +
            train("--nproc 2 " + kTiny + "--set runner.iterations=100000 --out " + run.string()) +
            "; echo exit=$?'",
        log);
  const int rank1 = pid_of_rank(log, 1);
  ASSERT_GT(rank1, 0) << read(log);
  ASSERT_TRUE(wait_for([&] { return has_iterations(run, 2); }, 120)) << read(log);
  kill(rank1, SIGTERM);
  ASSERT_TRUE(wait_for([&] { return read(log).find("exit=") != std::string::npos; }, 60))
      << read(log);
  const std::string out = read(log);
  EXPECT_NE(out.find("exit=130"), std::string::npos) << out;
  EXPECT_NE(out.find("continue with --resume"), std::string::npos) << out;
  const auto saved = load_policy(run / "latest.pt");
  std::ifstream metrics(run / "metrics.jsonl");
  int rows = 0;
  for (std::string l; std::getline(metrics, l);) ++rows;
  EXPECT_EQ(rows, saved.state.iteration);
}

}  // namespace
}  // namespace dppo
