// Real runs of `dppo train` on several processes over c10d Gloo on loopback: identical parameters,
// the curriculum of every rank, a lost or hung rank, a config that differs, a stop on one rank.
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

using testing::run_shell;

fs::path fresh_dir(const std::string& name) {
  const auto dir = testing::fresh_temp_dir("dppo_dist_" + name);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& p) { return testing::read_text(p); }

using testing::kTiny;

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
