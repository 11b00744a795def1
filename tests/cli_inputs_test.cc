// The real `dppo` program given bad input, help, stops and scenes: every input is checked before
// anything runs and named in its error; a stop keeps what was finished.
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
        " 2>&1 & p=$!; (sleep 120; kill -KILL $p) > /dev/null 2>&1 & w=$!; " +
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
