// End-to-end runs of the real `dppo` program: train, resume, interrupt, eval.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "dppo/runner/metrics_log.h"
#include "dppo/tasks/locomotion/robot.h"
#include "dppo/tasks/locomotion/scenes.h"
#include "support/cli_run.h"
#include "support/test_policies.h"

namespace {

namespace fs = std::filesystem;

using namespace dppo::testing::cli;  // run, fresh_dir, read, count_lines, kTiny

TEST(Metrics, RecentEpisodesKeepTheLastOnes) {
  dppo::RecentEpisodes recent(3);
  EXPECT_EQ(recent.count(), 0.0);
  const auto episode = [](double r, int length) {
    dppo::EpisodeRecord e;
    e.episode_return = r, e.length = length;
    return e;
  };
  recent.add({episode(1, 10), episode(2, 20)});
  EXPECT_EQ(recent.return_sum(), 3.0);
  recent.add({episode(3, 30), episode(4, 40), episode(5, 50)});  // 1 and 2 drop out
  EXPECT_EQ(recent.count(), 3.0);
  EXPECT_EQ(recent.return_sum(), 12.0);
  EXPECT_EQ(recent.length_sum(), 120.0);
}

TEST(Cli, TrainsResumesAndEvaluates) {
  const auto dir = fresh_dir("train");
  auto r = run("train " + kTiny + "--set runner.iterations=3 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "latest.pt"));
  EXPECT_TRUE(fs::exists(dir / "checkpoint_3.pt"));
  EXPECT_TRUE(fs::exists(dir / "config.toml"));
  EXPECT_EQ(count_lines(dir / "metrics.jsonl"), 3);
  EXPECT_NE(read(dir / "metrics.jsonl").find("\"value_loss\""), std::string::npos);

  // a second fresh run into the same directory would overwrite it: refused
  r = run("train " + kTiny + "--out " + dir.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--resume"), std::string::npos) << r.output;

  // resume continues the iteration count
  r = run("train --resume --set runner.iterations=5 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("it     4/5"), std::string::npos) << r.output;
  EXPECT_EQ(count_lines(dir / "metrics.jsonl"), 5);

  const auto json = dir / "table.json";
  r = run("eval --run " + dir.string() + " --episodes 20 --betas=-1,1 --out " + json.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string table = read(json);
  for (const char* key : {"\"metric\"", "\"beta\"", "\"episodes\": 20", "\"mean_return\"",
                          "\"fall_rate\"", "\"bridge_rate\""}) {
    EXPECT_NE(table.find(key), std::string::npos) << key << " in " << table;
  }

  for (const char* format : {"torchscript", "onnx", "runtime"}) {
    const auto file = dir / (std::string("policy.") + format);
    r = run("export --run " + dir.string() + " --format " + format + " --out " + file.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_GT(fs::file_size(file), 100u) << format;
  }
  r = run("export --run " + dir.string() + " --format onnx --out " + (dir / "latest.pt").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("is the checkpoint being exported"), std::string::npos) << r.output;
  r = run("export --run " + dir.string() + " --format runtime --with-critic --out x.bin");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("actor only"), std::string::npos) << r.output;

  // the report of the run: figures and a page
  const auto report = fresh_dir("train_report");
  r = run("report " + dir.string() + " --out " + report.string() + " --title tiny");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(report / "index.html"));
  EXPECT_TRUE(fs::exists(report / "training.png"));
  r = run("report /nonexistent/run --out " + report.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/nonexistent/run"), std::string::npos) << r.output;

  // a key that cannot change an evaluation is refused, naming it
  r = run("eval --run " + dir.string() + " --episodes 4 --set ppo.learning_rate=1e-3");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--set ppo.learning_rate: cannot change"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(risky_bridge.*) and env.*"), std::string::npos) << r.output;

  // a numbered checkpoint by iteration, as legged_gym's load_run + checkpoint
  r = run("eval --run " + dir.string() + " --iteration 3 --episodes 4 --betas=0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("checkpoint_3.pt: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("iteration 3;"), std::string::npos) << r.output;
  r = run("eval --run " + dir.string() + " --iteration 7 --episodes 4");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("checkpoint_7.pt: not found (the run's numbered checkpoints: 3"),
            std::string::npos)
      << r.output;
  // the run's own config: its sections only (a risky_bridge run holds no locomotion keys)
  r = run("config --run " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("num_envs = 16"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\n[risky_bridge]\n"), std::string::npos);
  EXPECT_EQ(r.output.find("\n[locomotion]\n"), std::string::npos);
  EXPECT_EQ(r.output.find("\n[sac]\n"), std::string::npos);
  r = run("config --run " + dir.string() + " --all");
  EXPECT_NE(r.output.find("\n[locomotion]\n"), std::string::npos);
}

// A fine-tune from another run's checkpoint: its config with the --set changes, its iteration
// count; the start's run directory is left as it was.
TEST(Cli, ANewRunStartsFromAnotherRunsCheckpoint) {
  const auto start = fresh_dir("start_from_a"), tune = fresh_dir("start_from_b");
  auto r = run("train " + kTiny + "--set runner.iterations=2 --out " + start.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto before = read(start / "metrics.jsonl");
  r = run("train --start-from " + (start / "latest.pt").string() +
          " --set policy.critic_sees_beta=true --set runner.iterations=4 --out " + tune.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("it     3/4"), std::string::npos) << r.output;
  EXPECT_EQ(count_lines(tune / "metrics.jsonl"), 2);
  const auto config = read(tune / "config.toml");
  EXPECT_NE(config.find("critic_sees_beta = true"), std::string::npos) << config;
  EXPECT_NE(config.find("num_envs = 16"), std::string::npos) << "the start's config";
  EXPECT_EQ(read(start / "metrics.jsonl"), before);

  r = run("train --start-from " + (start / "latest.pt").string() + " --resume --out " +
          tune.string());
  EXPECT_NE(r.exit_code, 0) << "--start-from with --resume";
  r = run("train --start-from " + (start / "latest.pt").string() +
          " --set critic.num_quantiles=9 --set runner.iterations=4 --out " +
          fresh_dir("start_from_c").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("critic."), std::string::npos) << r.output;
}

TEST(Cli, TrainsAndEvaluatesTheQuadruped) {
  const auto dir = fresh_dir("quadruped");
  auto r =
      run("train --task locomotion_flat --threads 2 --set env.num_envs=16 "
          "--set runner.steps_per_env=8 --set runner.iterations=2 --set "
          "critic.num_quantiles=8 --out " +
          dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(read(dir / "metrics.jsonl").find("\"episode/reward/tracking_lin_vel\""),
            std::string::npos);
  // a 1 s evaluation episode per robot, at two betas
  const auto json = dir / "table.json";
  r = run("eval --run " + dir.string() + " --episodes 8 --betas=-1.5,1.5 " +
          "--set locomotion.episode_length=1 --out " + json.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("lin_vel_error"), std::string::npos) << r.output;
  const std::string table = read(json);
  for (const char* key : {"\"episodes\": 8", "\"lin_vel_error\"", "\"mean_length\": 50"}) {
    EXPECT_NE(table.find(key), std::string::npos) << key << " in " << table;
  }
  EXPECT_EQ(table.find("bridge_rate"), std::string::npos) << "a risky_bridge column";
}

TEST(Cli, SameSeedOneThreadGivesTheSameRun) {
  const auto a = fresh_dir("det_a"), b = fresh_dir("det_b");
  const std::string args = "train " + kTiny + "--set runner.iterations=3 --out ";
  ASSERT_EQ(run(args + a.string()).exit_code, 0);
  ASSERT_EQ(run(args + b.string()).exit_code, 0);
  const auto strip_time = [](std::string s) {
    // metrics hold wall-clock fields; compare everything from "episodes" on but the time the
    // critic's calibration took
    std::string out;
    std::istringstream in(s);
    for (std::string line; std::getline(in, line);) {
      line = line.substr(line.find("\"episodes\""));
      const auto at = line.find("\"critic/seconds\":");
      if (at != std::string::npos) line.erase(at, line.find(',', at) + 1 - at);
      out += line;
    }
    return out;
  };
  EXPECT_EQ(strip_time(read(a / "metrics.jsonl")), strip_time(read(b / "metrics.jsonl")));
}

// the iterations of a run's metrics log, in order
std::vector<int> logged_iterations(const fs::path& metrics) {
  std::vector<int> iterations;
  std::ifstream f(metrics);
  for (std::string line; std::getline(f, line);) {
    const auto at = line.find("\"iteration\":");
    iterations.push_back(at == std::string::npos ? -1 : std::atoi(line.c_str() + at + 12));
  }
  return iterations;
}

TEST(Cli, AKillBetweenTheMetricsRowAndTheCheckpointLeavesAConsistentRun) {
  const auto dir = fresh_dir("kill_between");
  auto r = run("train " + kTiny + "--set runner.iterations=3 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // as a kill leaves it: iteration 4's row written, its checkpoint not, a torn row after it
  std::string metrics = read(dir / "metrics.jsonl");
  const auto at = metrics.rfind("{\"iteration\":3,");
  ASSERT_NE(at, std::string::npos) << metrics;
  std::string row4 = metrics.substr(at);
  row4.replace(0, 15, "{\"iteration\":4,");
  std::ofstream(dir / "metrics.jsonl", std::ios::app) << row4 << "{\"iteration\":5,\"tot";
  r = run("train --resume --set runner.iterations=5 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(logged_iterations(dir / "metrics.jsonl"), (std::vector<int>{1, 2, 3, 4, 5}));
}

// A disk that fills mid-run, as a file-size limit makes it (SIGXFSZ ignored, so writes fail
// with EFBIG as they fail with ENOSPC on a full disk): the trainer stops naming the file, the
// last checkpoint stays good, and a resume on a disk with room continues the run consistently.
TEST(Cli, AFullDiskStopsTheRunNamingTheFileAndKeepsTheLastCheckpoint) {
  const auto dir = fresh_dir("full_disk");
  auto r = run("train " + kTiny + "--set runner.iterations=2 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto before = read(dir / "latest.pt");
  const auto limit_kb = before.size() / 1024 / 2;  // room for the logs, not for a checkpoint
  ASSERT_GT(limit_kb * 1024, fs::file_size(dir / "config.toml"));
  r = dppo::testing::run_shell("trap '' XFSZ; ulimit -f " + std::to_string(limit_kb) + "; " +
                               DPPO_CLI + " train --resume --set runner.iterations=4 --out " +
                               dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(dir.string()), std::string::npos) << r.output;
  EXPECT_EQ(read(dir / "latest.pt"), before) << "the last good checkpoint is untouched";
  r = run("train --resume --set runner.iterations=4 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(logged_iterations(dir / "metrics.jsonl"), (std::vector<int>{1, 2, 3, 4}));
}

TEST(Cli, ARunDirectoryThatCannotBeIsNamed) {
  const auto file = fresh_dir("out_is_a_file");
  std::ofstream(file) << "x";
  for (const std::string& out : {file.string(), std::string("/proc/dppo_cannot_be_here")}) {
    const auto r = run("train " + kTiny + "--set runner.iterations=1 --out " + out);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find(out + ": cannot be the run directory"), std::string::npos) << r.output;
  }
}

TEST(Cli, ANumericallyExplodingRunStopsNamingTheTermAndKeepsFiniteCheckpoints) {
  const auto dir = fresh_dir("explode");
  const auto r = run("train " + kTiny +
                     "--set ppo.schedule=fixed --set ppo.learning_rate=1 "
                     "--set ppo.entropy_coef=100 --set ppo.max_grad_norm=1e9 "
                     "--set runner.iterations=40 --out " +
                     dir.string());
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("not finite"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("iteration "), std::string::npos) << r.output;
  if (fs::exists(dir / "latest.pt")) {  // what was saved evaluates to finite numbers
    const auto e = run("eval --checkpoint " + (dir / "latest.pt").string() + " --episodes 8");
    EXPECT_EQ(e.exit_code, 0) << e.output;
    EXPECT_EQ(e.output.find("nan"), std::string::npos) << e.output;
  }
}

TEST(Cli, ASecondTrainerOnTheSameRunDirectoryIsRefused) {
  const auto dir = fresh_dir("lock");
  const std::string first =
      std::string(DPPO_CLI) + " train " + kTiny + "--set runner.iterations=100000 --out " +
      dir.string() + " > /dev/null 2>&1 & pid=$!; while [ ! -f " + (dir / "latest.pt").string() +
      " ]; do sleep 0.1; done; " + DPPO_CLI + " train --resume --out " + dir.string() +
      " 2>&1; echo rc=$?; kill -9 $pid; wait $pid 2>/dev/null";
  const auto r = dppo::testing::run_shell(first);
  EXPECT_NE(r.output.find("another dppo train"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rc=1"), std::string::npos) << r.output;
  // the killed trainer left no stale lock: resuming works
  const auto resumed =
      run("train --resume --set runner.iterations=" +
          std::to_string(count_lines(dir / "metrics.jsonl") + 1) + " --out " + dir.string());
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
}

// An evaluation of many episodes, stopped half a second after its header: it is gone within two
// seconds (the cell in progress is abandoned), exits 130, says so and writes no complete table.
TEST(Cli, EvalEndsPromptlyOnSigtermAndSaysItIsPartial) {
  const auto dir = fresh_dir("sigterm");
  ASSERT_EQ(run("train " + kTiny + "--set runner.iterations=1 --out " + dir.string()).exit_code, 0);
  const std::string out = (dir / "sweep.json").string(), log = (dir / "log").string();
  const std::string command =
      std::string(DPPO_CLI) + " eval --run " + dir.string() + " --episodes 100000 --out " + out +
      " > " + log + " 2>&1 & pid=$!; for i in $(seq 600); do grep -q iteration " + log +
      " && break; sleep 0.05; done; sleep 0.5; "
      "kill -0 $pid 2>/dev/null || echo finished-early; kill -TERM $pid; "
      "for i in $(seq 20); do kill -0 $pid 2>/dev/null || { wait $pid; echo gone rc=$?; exit 0; }; "
      "sleep 0.1; done; echo alive; kill -9 $pid";
  const auto r = dppo::testing::run_shell(command);
  EXPECT_EQ(r.output.find("finished-early"), std::string::npos) << "make the evaluation longer";
  EXPECT_NE(r.output.find("gone rc=130"), std::string::npos) << r.output;
  EXPECT_NE(dppo::testing::read_text(log).find("interrupted after 0 of"), std::string::npos)
      << dppo::testing::read_text(log);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::exists(out + ".partial"));
}

TEST(Cli, InterruptKeepsTheLastCheckpointAndResumes) {
  const auto dir = fresh_dir("interrupt");
  const std::string command = std::string(DPPO_CLI) + " train " + kTiny +
                              "--set runner.iterations=100000 --out " + dir.string() +
                              " > /dev/null 2>&1 & pid=$!; "
                              "while [ ! -f " +
                              (dir / "latest.pt").string() +
                              " ]; do sleep 0.1; done; kill -INT $pid; wait $pid; echo $?";
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[64] = {};
  ASSERT_TRUE(fgets(buffer, sizeof buffer, pipe));
  pclose(pipe);
  EXPECT_EQ(std::atoi(buffer), 130) << "a clean stop exits with 130";
  const int lines = count_lines(dir / "metrics.jsonl");
  ASSERT_GE(lines, 1);
  const auto r = run("train --resume --set runner.iterations=" + std::to_string(lines + 1) +
                     " --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(count_lines(dir / "metrics.jsonl"), lines + 1);
}

}  // namespace
