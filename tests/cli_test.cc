// End-to-end runs of the real `dppo` program: train, resume, interrupt, eval, bad input.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/cli_run.h"
#include "dppo/runner/metrics_log.h"
#include "dppo/tasks/locomotion/robot.h"
#include "dppo/tasks/locomotion/scenes.h"
#include "support/test_policies.h"

namespace {

namespace fs = std::filesystem;

using Result = dppo::testing::CliResult;
Result run(const std::string& args) { return dppo::testing::run_cli(args); }

fs::path fresh_dir(const std::string& name) {
  return dppo::testing::fresh_temp_dir("dppo_cli_" + name);
}

std::string read(const fs::path& p) { return dppo::testing::read_text(p); }

int count_lines(const fs::path& p) {
  std::ifstream f(p);
  int n = 0;
  for (std::string line; std::getline(f, line);) ++n;
  return n;
}

const std::string kTiny =
    "--task risky_bridge --threads 1 --set env.num_envs=16 --set runner.steps_per_env=8 "
    "--set critic.num_quantiles=8 --set policy.actor_hidden=[16] --set policy.critic_hidden=[16] ";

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

TEST(Cli, BadInputGivesClearErrors) {
  const auto dir = fresh_dir("bad");
  fs::create_directories(dir);
  std::ofstream(dir / "bad.toml") << "[ppo]\nlearning_rat = 1\n";
  auto r = run("train --config " + (dir / "bad.toml").string() + " --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("bad.toml:2: key 'ppo.learning_rat': unknown key"), std::string::npos)
      << r.output;
  r = run("train --task walker --out " + dir.string());
  EXPECT_NE(r.output.find("unknown task 'walker'"), std::string::npos) << r.output;
  r = run("eval --checkpoint " + (dir / "bad.toml").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("not a dppo checkpoint"), std::string::npos) << r.output;
  r = run("train --set ppo.gamma=2 --out " + dir.string());
  EXPECT_NE(r.output.find("--set: key 'ppo.gamma': value 2 is out of range"), std::string::npos)
      << r.output;
}

// Betas that are not numbers, or outside the range the policy was trained on, are refused before
// anything runs, by every command that runs a policy at a beta.
TEST(Cli, BetasOutsideThePoliciesRangeAreRefused) {
  const auto dir = fresh_dir("betas");
  auto r = run("train " + kTiny + "--set runner.iterations=1 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string eval = "eval --run " + dir.string() + " --episodes 4 ";
  // as they are parsed: none is a beta of any metric
  for (const char* beta : {"nan", "inf", "-inf", "1e308"}) {
    r = run(eval + "--betas=" + beta);
    EXPECT_NE(r.exit_code, 0) << beta;
    EXPECT_NE(r.output.find("--betas: expected a finite number in [-100, 100]"), std::string::npos)
        << r.output;
    EXPECT_EQ(r.output.find("mean_return"), std::string::npos) << r.output;  // no table
  }
  r = run(eval + "--betas=3");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("beta 3: outside the range the policy was trained on [-1.5, 1.5]"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("risk-averse"), std::string::npos) << r.output;  // the sign convention
  r = run(eval + "--betas=3 --allow-extrapolation");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = run("calibrate --run " + dir.string() + " --episodes 4 --betas=nan");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--betas: expected a finite number"), std::string::npos) << r.output;
  r = run("stepup --checkpoint " + dppo::testing::flat_checkpoint().string() + " --betas=nan");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--betas: expected a finite number"), std::string::npos) << r.output;
}

TEST(Cli, TrialCommandsCheckTheirInputsBeforeSimulating) {
  const std::string flat = " --checkpoint " + dppo::testing::flat_checkpoint().string();
  auto r = run("stepup" + flat + " --heights=-0.1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--heights: expected a finite number in (0, 1.5], got '-0.1'"),
            std::string::npos)
      << r.output;
  r = run("navigate" + flat + " --route /nonexistent/route.toml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent/route.toml"), std::string::npos) << r.output;
  r = run("navigate" + flat + " --route " + std::string(DPPO_SOURCE_DIR) +
          "/configs/routes/course_around.toml --planner fixed:9");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("planner 'fixed:9'"), std::string::npos) << r.output;
  r = run("stepup" + flat + " --heights 0.1 --trials 1 --duration 0.1 --threads 2");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("iteration 0; "), std::string::npos) << r.output;  // the header
  EXPECT_NE(r.output.find("refusal: never engaged"), std::string::npos) << r.output;
}

// SIGTERM during a long table: the cell in progress finishes, the finished rows are printed and
// kept in OUT.partial (OUT itself is not written), exit code 130.
TEST(Cli, AStoppedStepUpKeepsItsFinishedRowsAsPartial) {
  const fs::path dir = dppo::testing::fresh_temp_dir("dppo_cli_partial");
  fs::create_directories(dir);
  const std::string out = (dir / "t.json").string(), log = (dir / "log").string();
  const std::string command =
      std::string(DPPO_CLI) + " stepup --checkpoint " + dppo::testing::flat_checkpoint().string() +
      " --heights 0.1,0.15,0.2,0.25,0.3,0.35,0.4,0.45,0.5,0.55 --trials 2 --out " + out;
  // waits for the header (the handler is in place), then stops the command
  const auto r = dppo::testing::run_shell(
      command + " > " + log + " 2>&1 & p=$!; for i in $(seq 600); do grep -q iteration " + log +
      " && break; sleep 0.1; done; kill -TERM $p; wait $p; echo rc=$?");
  EXPECT_NE(r.output.find("rc=130"), std::string::npos)
      << r.output << dppo::testing::read_text(log);
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(fs::exists(out + ".partial")) << dppo::testing::read_text(log);
  const std::string partial = dppo::testing::read_text(out + ".partial");
  EXPECT_EQ(partial.front(), '[');
  const size_t rows = [&] {
    size_t n = 0;
    for (size_t at = partial.find("\"step_height\""); at != std::string::npos;
         at = partial.find("\"step_height\"", at + 1)) {
      ++n;
    }
    return n;
  }();
  EXPECT_LT(rows, 50u);  // of 10 heights x 5 betas
  EXPECT_NE(dppo::testing::read_text(log).find("interrupted after"), std::string::npos);
  fs::remove_all(dir);
}

// export-scene writes what MuJoCo itself loads: the course's height field as dppo simulates it
// (the same heights, size and placement), the robot above the start with a "start" keyframe.
TEST(Cli, ExportedScenesLoadInMuJoCoWithTheSimulatedTerrain) {
  using namespace dppo;
  const fs::path dir = dppo::testing::fresh_temp_dir("dppo_cli_scene");
  fs::create_directories(dir);
  const auto r = run("export-scene --scene course --out " + (dir / "course.xml").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(dir / "course.hfield.bin"));
  char error[500] = "";
  mjModel* loaded = mj_loadXML((dir / "course.xml").c_str(), nullptr, error, sizeof error);
  ASSERT_NE(loaded, nullptr) << error;
  const PlayScene scene = make_play_scene("course", TerrainConfig{}, 1);
  const MjModelPtr simulated = build_scene(&*scene.terrain, LocomotionConfig{});
  ASSERT_EQ(loaded->nhfielddata, simulated->nhfielddata);
  float worst = 0;
  for (int k = 0; k < loaded->nhfielddata; ++k) {
    worst = std::max(worst, std::abs(loaded->hfield_data[k] - simulated->hfield_data[k]));
  }
  EXPECT_LT(worst, 1e-6f);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(loaded->hfield_size[k], simulated->hfield_size[k], 1e-9);
  const int floor = mj_name2id(loaded, mjOBJ_GEOM, "floor");
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(loaded->geom_pos[3 * floor + k], simulated->geom_pos[3 * floor + k], 1e-9);
  }
  ASSERT_EQ(loaded->nkey, 1);
  EXPECT_NEAR(loaded->key_qpos[0], scene.start.x, 1e-9);
  EXPECT_NEAR(loaded->key_qpos[2], scene.terrain->field.height_at(scene.start.x, 0) + 0.6, 1e-6);
  EXPECT_NEAR(loaded->key_qpos[8], default_joint_angles()[1], 1e-9);
  mj_deleteModel(loaded);
  EXPECT_EQ(run("export-scene --scene course --out " + (dir / "x.obj").string()).exit_code, 1);
  fs::remove_all(dir);
}

TEST(Cli, UnknownCommandsGetADidYouMeanAndHelpTakesACommand) {
  auto r = run("trian --out x");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("unknown command 'trian'; did you mean 'train'?"), std::string::npos)
      << r.output;
  r = run("help eval");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--episodes"), std::string::npos) << r.output;
  r = run("help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("stepup"), std::string::npos) << r.output;
  r = run("--version");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.rfind("dppo 0.1.0 (commit ", 0), 0u) << r.output;
}

// Config inputs are regular files of bounded size, read with their path in every error; a key
// of very many dotted parts is refused before toml++ (which it would crash) sees it.
TEST(Cli, ConfigInputsThatCannotBeReadAreRefusedWithTheirPath) {
  const auto dir = fresh_dir("config_inputs");
  fs::create_directories(dir);
  auto r = run("train --config " + (dir / "missing.toml").string() + " --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("missing.toml: cannot open: No such file"), std::string::npos)
      << r.output;
  r = run("train --config /dev/zero --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/dev/zero: is not a regular file"), std::string::npos) << r.output;
  const auto fifo = dir / "fifo.toml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  r = run("train --config " + fifo.string() + " --out " + dir.string());  // would block for ever
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("is not a regular file"), std::string::npos) << r.output;
  {
    std::ofstream big(dir / "big.toml");
    big << "# " << std::string(2 << 20, 'x') << "\n";
  }
  r = run("train --config " + (dir / "big.toml").string() + " --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("more than the 1048576"), std::string::npos) << r.output;
  std::string deep = "a";
  for (int k = 0; k < 30000; ++k) deep += ".a";
  {
    std::ofstream file(dir / "deep.toml");
    file << deep << " = 1\n";
  }
  r = run("train --config " + (dir / "deep.toml").string() + " --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.output.substr(0, 300);  // not 139 (SIGSEGV)
  EXPECT_NE(r.output.find("deep.toml:1: a key of more than 64 dotted parts"), std::string::npos)
      << r.output.substr(0, 300);
  r = run("train --set " + deep + "=1 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.output.substr(0, 300);
  EXPECT_NE(r.output.find("a key of more than 64 dotted parts"), std::string::npos)
      << r.output.substr(0, 300);
}

TEST(Cli, HelpExplainsEveryCommand) {
  std::vector<std::string> commands = {"train", "eval", "config", "export", "stepup"};
#ifdef DPPO_WITH_VIZ
  commands.insert(commands.end(), {"play", "record"});
#endif
  for (const auto& command : commands) {
    const auto r = run(command + " --help");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.output.find("--"), std::string::npos) << command;
  }
}

}  // namespace

// Every numeric option of the trial, view and evaluation commands takes a finite number in its
// documented range (in_range): NaN, inf, negative and huge values are refused with the range
// before anything runs (NaN once crashed navigate and record; 1e8 trials took 22 GB; 1e9 s of
// duration never ended).
TEST(Cli, NumericOptionsRefuseNanInfinityAndValuesOutOfRange) {
  const std::string policy = " --checkpoint " + dppo::testing::flat_checkpoint().string();
  const std::string route =
      " --route " + std::string(DPPO_SOURCE_DIR) + "/configs/routes/course_around.toml";
  const std::vector<std::string> calls = {
      "stepup" + policy + " --speed nan",
      "stepup" + policy + " --speed inf",
      "stepup" + policy + " --duration nan",
      "stepup" + policy + " --duration 1e9",
      "stepup" + policy + " --trials 100000000",
      "stepup" + policy + " --trials -3",
      "course" + policy + " --speed nan",
      "course" + policy + " --speed 1e9",
      "navigate" + policy + route + " --start-noise nan",
      "navigate" + policy + route + " --start-noise 1e9",
      "record" + policy + " --spacing nan --out /tmp/dppo_never.mp4",
      "calibrate" + policy + " --snapshot-steps -1",
      "calibrate" + policy + " --episodes 0",
      "eval" + policy + " --episodes nan",
      "eval --run " + dppo::testing::flat_checkpoint().parent_path().string() + " --iteration -1",
  };
  for (const auto& call : calls) {
    const auto r = run(call);
    EXPECT_NE(r.exit_code, 0) << call << "\n" << r.output;
    EXPECT_NE(r.output.find("expected a finite number in"), std::string::npos) << call << "\n"
                                                                               << r.output;
  }
}

// A stop ends a cell in progress at its next physics step, however long the cell: the cut cell
// is no row (before, SIGTERM waited for the cell: 500 s of simulated time of the step-up here,
// a 900 m route of navigate).
TEST(Cli, AStopEndsTheCellInProgress) {
  const fs::path dir = dppo::testing::fresh_temp_dir("dppo_cli_stop_cell");
  fs::create_directories(dir);
  const std::string route = (dir / "far.toml").string();
  dppo::testing::write_text(route,
                            "scene = \"flat\"\ntime_limit = 3600\n[[segment]]\nto = [900, 0]\n");
  const std::string policy = " --checkpoint " + dppo::testing::flat_checkpoint().string();
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"stepup" + policy + " --heights 0.1 --trials 4 --duration 500", "\"step_height\""},
      {"navigate" + policy + " --route " + route + " --trials 2 --planner fixed:0", "\"route\""}};
  for (const auto& [command, row_key] : commands) {
    const std::string out = (dir / "t.json").string(), log = (dir / "log").string();
    // a watchdog kills the command after 120 s (exit 137): the cell would have run on
    const auto r = dppo::testing::run_shell(
        std::string(DPPO_CLI) + " " + command + " --out " + out + " > " + log +
        " 2>&1 & p=$!; (sleep 120; kill -KILL $p) 2>/dev/null & w=$!; " +
        "for i in $(seq 600); do grep -q iteration " + log +
        " && break; sleep 0.1; done; sleep 1; kill -TERM $p; wait $p; echo rc=$?; kill $w");
    EXPECT_NE(r.output.find("rc=130"), std::string::npos)
        << command << "\n"
        << r.output << dppo::testing::read_text(log);
    ASSERT_TRUE(fs::exists(out + ".partial")) << command << "\n" << dppo::testing::read_text(log);
    EXPECT_EQ(dppo::testing::read_text(out + ".partial").find(row_key), std::string::npos);
    fs::remove(out + ".partial");
  }
  fs::remove_all(dir);
}

// Inputs that once passed silently: a help for a misspelt command, a step scene without its
// height (it used 0.27 m), a route whose end lies within the follower's reach of its start
// ("reached" in 0.00 s).
TEST(Cli, MisspeltHelpEmptySceneValuesAndRoutesEndingAtTheStartAreRefused) {
  auto r = run("help trian");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("did you mean 'train'?"), std::string::npos) << r.output;
  const auto dir = fresh_dir("silent_inputs");
  fs::create_directories(dir);
  r = run("export-scene --scene step: --out " + (dir / "s.xml").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("scene 'step:': expected a value after ':'"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "s.xml"));
  const std::string route = (dir / "near.toml").string();
  dppo::testing::write_text(route, "scene = \"flat\"\n[[segment]]\nto = [0.2, 0.1]\n");
  r = run("navigate --checkpoint " + dppo::testing::flat_checkpoint().string() + " --route " +
          route);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("key 'segment[1].to': the last waypoint lies within 0.4 m"),
            std::string::npos)
      << r.output;
}

// One evaluation protocol: the table `dppo train --eval-episodes` prints is the one `dppo eval`
// prints for the same checkpoint (they used two seeds, so one checkpoint had two tables).
TEST(Cli, TrainsEvaluationIsDppoEvals) {
  const auto dir = fresh_dir("eval_protocol");
  const auto trained =
      run("train " + kTiny + "--set runner.iterations=2 --eval-episodes 40 --out " + dir.string());
  ASSERT_EQ(trained.exit_code, 0) << trained.output;
  const auto evaluated = run("eval --run " + dir.string() + " --episodes 40");
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.output;
  const auto table = [](const std::string& output) {  // from the seed line to the table's end
    const auto at = output.find("evaluation seed");
    EXPECT_NE(at, std::string::npos) << output;
    const auto end = output.find("table: ", at);
    return output.substr(at, end == std::string::npos ? std::string::npos : end - at);
  };
  EXPECT_EQ(table(trained.output), table(evaluated.output));
}
