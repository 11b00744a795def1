// The quadruped's protocols: scenes, the step-up, the course, their trials and critic probes, the
// risk sweep on the quadruped.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>

#include "dppo/config/config_file.h"
#include "dppo/eval/quadruped/obstacle_course.h"
#include "dppo/eval/quadruped/step_up.h"
#include "dppo/eval/risk_sweep.h"
#include "dppo/play/play_session.h"
#include "dppo/play/teleop.h"
#include "dppo/play/timeline.h"
#include "dppo/tasks/locomotion/scenes.h"
#include "support/cli_run.h"
#include "support/test_policies.h"

namespace dppo {
namespace {

namespace fs = std::filesystem;
using dppo::testing::flat_checkpoint;
TEST(Scenes, ObstacleCourseHasThePapersObstacles) {
  const PlayScene scene = make_play_scene("course", TerrainConfig{}, 1);
  ASSERT_TRUE(scene.terrain);
  const HeightField& f = scene.terrain->field;
  const double start = f.height_at(scene.start.x, scene.start.y);
  EXPECT_NEAR(start, 0.75, 1e-6);
  EXPECT_NEAR(f.height_at(3.25, 0), 0.50, 1e-6);                         // first 25 cm step down
  EXPECT_NEAR(f.height_at(4.25, 0), 0.0, 1e-6);                          // bottom of the stairs
  EXPECT_NEAR(f.height_at(8.2, 0), 0.55, 1e-6);                          // the barrier ...
  EXPECT_NEAR(f.height_at(8.2, 3), 0.0, 1e-6);                           // ... with a way around it
  EXPECT_NEAR(f.height_at(13.0, 0), 0.425, 1e-6);                        // half way up the ramp
  EXPECT_NEAR(f.height_at(16.0, 0) - f.height_at(19.0, 0), 0.85, 1e-6);  // the pit
}

TEST(Scenes, StepAndTerrainScenes) {
  const PlayScene step = make_play_scene("step:0.41", TerrainConfig{}, 1);
  const HeightField& f = step.terrain->field;
  EXPECT_NEAR(
      f.height_at(step.start.x + 1.5, step.start.y) - f.height_at(step.start.x, step.start.y), 0.41,
      1e-6);
  const PlayScene stairs = make_play_scene("stairs_down:9", TerrainConfig{}, 1);
  EXPECT_GT(stairs.terrain->field.height_at(stairs.start.x, stairs.start.y), 1.0);
  const PlayScene pit = make_play_scene("pit:4", TerrainConfig{}, 1);
  EXPECT_NEAR(pit.terrain->field.height_at(pit.start.x, pit.start.y), -0.4, 1e-6);
  EXPECT_FALSE(make_play_scene("flat", TerrainConfig{}, 1).terrain);
  for (const char* bad : {"moon", "stairs_up:12", "step:high", "stairs_up:2.5"}) {
    EXPECT_THROW(make_play_scene(bad, TerrainConfig{}, 1), std::invalid_argument) << bad;
  }
  try {
    make_play_scene("moon", TerrainConfig{}, 1);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("flat | course | step"), std::string::npos);
  }
  const auto poses = side_by_side({1, 2, 0.5}, 3, 1.5);
  EXPECT_EQ(poses[0].y, 0.5);
  EXPECT_EQ(poses[2].y, 3.5);
  EXPECT_EQ(poses[1].x, 1.0);
}

TEST(Scenes, RiskAversionColoursFollowTheMetricsSign) {
  EXPECT_GT(risk_aversion(RiskMetric::kWang, 1.5), 0.8);
  EXPECT_LT(risk_aversion(RiskMetric::kWang, -1.5), -0.8);
  EXPECT_NEAR(risk_aversion(RiskMetric::kWang, 0), 0, 1e-12);
  EXPECT_GT(risk_aversion(RiskMetric::kCvar, 0.1), 0.8);
  EXPECT_NEAR(risk_aversion(RiskMetric::kCvar, 1.0), 0, 1e-12);
}

TEST(StepUp, EveryTrialHasOneOutcome) {
  StepUpOptions options;
  options.checkpoint = flat_checkpoint();
  options.heights = {0.41};
  options.betas = {-1.0, 1.0};
  options.trials = 4;
  options.duration = 1.0;
  const auto rows = step_up_experiment(options);
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& r : rows) {
    EXPECT_EQ(r.outcomes.trials, 4);
    EXPECT_NEAR(r.outcomes.refusal + r.outcomes.failure + r.outcomes.success, 1.0, 1e-12);
    EXPECT_EQ(r.outcomes.success, 0.0);  // an untrained policy does not get up 41 cm in 1 s
    EXPECT_LE(r.outcomes.fell, r.outcomes.failure + 1e-12);
  }
  const auto json = nlohmann::json::parse(step_up_json(rows));
  ASSERT_EQ(json.size(), 2u);
  EXPECT_DOUBLE_EQ(json[0]["step_height"].get<double>(), 0.41);
  EXPECT_DOUBLE_EQ(json[0]["beta"].get<double>(), -1.0);
  EXPECT_EQ(json[0]["trials"].get<int>(), 4);
}

TEST(Trials, TallyCountsEachTrialOnceAndFallsAsFailures) {
  std::vector<TrialRecord> records(5);
  records[0].tried = true;                                     // failure
  records[1].succeeded = true, records[1].success_time = 2.0;  // success
  records[2].fell = true;                                      // failure, fell
  records[4].succeeded = records[4].fell = true;               // fell first: failure
  records[3].success_time = 7.0;                               // refusal: its time is ignored
  records[2].end_position = {1.5, 0.1, 0.2}, records[2].mean_speed = 0.3;
  const TrialOutcomes o = tally(records);
  EXPECT_EQ(o.trials, 5);
  EXPECT_DOUBLE_EQ(o.refusal, 0.2);
  EXPECT_DOUBLE_EQ(o.failure, 0.6);
  EXPECT_DOUBLE_EQ(o.success, 0.2);
  EXPECT_DOUBLE_EQ(o.fell, 0.4);
  EXPECT_DOUBLE_EQ(o.mean_success_time, 2.0);
  // each failure keeps where it ended and how fast it went, in the JSON row too
  ASSERT_EQ(o.failed.size(), 3u);
  EXPECT_EQ(o.refused.size(), 1u);
  EXPECT_TRUE(o.failed[1].fell);
  EXPECT_DOUBLE_EQ(o.failed[1].end_position[0], 1.5);
  Json row;
  add_outcome_json(o, row);
  EXPECT_DOUBLE_EQ(row["failed_trials"][1]["mean_speed"].get<double>(), 0.3);
  EXPECT_EQ(tally({}).trials, 0);
}

TEST(Trials, ApproachValuesAverageQuantilesLevelByLevelAndSplitByFalls) {
  std::vector<TrialRecord> records(4);
  records[0].approach = {{1.0, 3.0}, 2.0, 1.5};
  records[1].approach = {{3.0, 5.0}, 4.0, 3.5};
  records[1].fell = true;
  records[2].approach = {{2.0, 7.0}, 4.5, 3.0};
  // records[3] never reached the approach line
  const ApproachValues a = tally(records).approach;
  EXPECT_EQ(a.trials, 3);
  EXPECT_EQ(a.quantiles, (std::vector<double>{2.0, 5.0}));
  EXPECT_DOUBLE_EQ(a.mean, 3.5);
  EXPECT_DOUBLE_EQ(a.risk_value, 8.0 / 3.0);
  EXPECT_DOUBLE_EQ(*a.mean_fell, 4.0);
  EXPECT_DOUBLE_EQ(*a.mean_kept, 3.25);
  EXPECT_FALSE(tally({records[0]}).approach.mean_fell.has_value());
}

TEST(Trials, ProbesReadTheCriticWhereTheBasePassesAndWhatFollowedIsRealised) {
  TrialSetup setup{.checkpoint = flat_checkpoint(),
                   .scene = "step:0.41",
                   .offsets = spread_starts(3, 1.0, 1.0, 5),
                   .duration = 0.2,
                   .probes = {{"behind", -2.0}, {"beyond", 100.0}}};
  const auto records = run_trials(setup, [](const RobotView&, TrialRecord&) {});
  for (const auto& r : records) {
    ASSERT_EQ(r.probes.readings().size(), 1u);  // never passed "beyond"
    const auto& reading = r.probes.readings()[0];
    EXPECT_EQ(reading.name, "behind");
    EXPECT_EQ(reading.step, 1);  // read after the first step, its reward before the reading
    ASSERT_GT(reading.quantiles.size(), 1u);
    // upright at the end: one realised return per quantile of the last state
    ASSERT_EQ(reading.realised.size(), reading.quantiles.size());
    for (double g : reading.realised) EXPECT_TRUE(std::isfinite(g));
  }
  const auto probes = tally(records).probes;
  ASSERT_EQ(probes.size(), 1u);
  EXPECT_EQ(probes[0].trials, 3);
  EXPECT_EQ(probes[0].observed.size(), probes[0].levels.size());
}

TEST(Trials, TheCriticIsReadOnceWhenTheBasePassesTheApproachLine) {
  TrialSetup setup{.checkpoint = flat_checkpoint(),
                   .scene = "step:0.41",
                   .offsets = spread_starts(3, 1.0, 1.0, 5),
                   .beta = 1.0,  // Wang: averse, below the mean
                   .duration = 0.1,
                   .approach_x = -2.0};  // behind every start: read at the first step
  const auto records = run_trials(setup, [](const RobotView&, TrialRecord&) {});
  for (const auto& r : records) {
    const auto& q = r.approach.quantiles;
    ASSERT_GT(q.size(), 1u);
    EXPECT_TRUE(std::is_sorted(q.begin(), q.end()));
    EXPECT_NEAR(r.approach.mean, std::accumulate(q.begin(), q.end(), 0.0) / q.size(), 1e-9);
    EXPECT_LT(r.approach.risk_value, r.approach.mean);
  }
  EXPECT_EQ(tally(records).approach.trials, 3);
  setup.approach_x = 5.0;  // beyond the step: never reached in 0.1 s
  EXPECT_EQ(tally(run_trials(setup, [](const RobotView&, TrialRecord&) {})).approach.trials, 0);
}

TEST(Course, JudgesEngagementAndCrossingFromFeetAndBase) {
  SessionOptions options;
  options.checkpoint = flat_checkpoint();
  options.scene = "course";
  PlaySession session(options);
  mjData* d = session.data(0);
  std::vector<int> feet = {mj_name2id(session.model(), mjOBJ_GEOM, "LF_FOOT")};
  ASSERT_GE(feet[0], 0);
  const RobotView view{session.model(), d, feet, session.scene().start};
  auto judge = [&](const std::string& route, double foot_x, double foot_z, double base_x,
                   double base_y) {
    mjtNum* foot = d->geom_xpos + 3 * feet[0];
    foot[0] = foot_x, foot[1] = 0, foot[2] = foot_z;
    d->qpos[0] = base_x, d->qpos[1] = base_y;
    TrialRecord record;
    judge_course_trial(course_route(route), view, record);
    return std::pair{record.tried, record.succeeded};
  };
  using Judged = std::pair<bool, bool>;
  // barrier (8.0 m, 55 cm): a foot raised beside its face engages, one on the ground does not
  EXPECT_EQ(judge("barrier", 7.95, 0.35, 7.5, 0), (Judged{true, false}));
  EXPECT_EQ(judge("barrier", 7.95, 0.05, 7.5, 0), (Judged{false, false}));
  EXPECT_EQ(judge("barrier", 8.2, 0.05, 9.1, 0.5), (Judged{true, true}));
  EXPECT_EQ(judge("barrier", 7.0, 0.05, 9.1, 2.5), (Judged{false, false}));  // went around
  // stairs down (edge 3.0 m): a foot must be over the drop
  EXPECT_EQ(judge("stairs_down", 3.01, 0.75, 2.6, 0), (Judged{false, false}));
  EXPECT_EQ(judge("stairs_down", 3.05, 0.60, 2.7, 0), (Judged{true, false}));
  EXPECT_EQ(judge("stairs_down", 5.5, 0.0, 5.1, -3.0), (Judged{true, true}));
  EXPECT_EQ(judge("pit", 16.9, 0.85, 17.9, 0), (Judged{false, false}));
  EXPECT_THROW(course_route("lava"), std::invalid_argument);
}

TEST(Course, EveryTrialHasOneOutcome) {
  CourseOptions options;
  options.checkpoint = flat_checkpoint();
  options.routes = {"barrier"};
  options.betas = {0.0};
  options.trials = 3;
  const auto rows = course_experiment(options);
  ASSERT_EQ(rows.size(), 1u);
  const TrialOutcomes& o = rows[0].outcomes;
  EXPECT_EQ(o.trials, 3);
  EXPECT_NEAR(o.refusal + o.failure + o.success, 1.0, 1e-12);
  EXPECT_EQ(o.success, 0.0);  // an untrained policy does not get over a 55 cm barrier
  EXPECT_DOUBLE_EQ(rows[0].duration, 2 * (9.0 - 6.5 + 0.5) / 1.0 + 3.0);
  const auto json = nlohmann::json::parse(course_json(rows));
  EXPECT_EQ(json[0]["route"].get<std::string>(), "barrier");
  EXPECT_EQ(json[0]["trials"].get<int>(), 3);
}

TEST(RiskSweep, EvaluatesAtThePenaltiesTrainingReached) {
  auto loaded = load_policy(flat_checkpoint());
  loaded.config.locomotion.episode_length = 1.0;
  auto torques = [&](int64_t total_steps) {
    loaded.state.total_steps = total_steps;
    const auto rows = risk_sweep(loaded, {0.0}, 2, 1);
    return rows.at(0).task_metric("reward/torques");
  };
  const int64_t envs = loaded.config.env.num_envs;
  const double fresh = torques(0);
  const double trained = torques(envs * loaded.config.locomotion.rewards.penalty_steps);
  ASSERT_LT(trained, 0.0);
  // the curriculum starts the torque penalty at a quarter of its weight
  EXPECT_NEAR(fresh / trained, loaded.config.locomotion.rewards.penalty_start, 2e-3);
}

TEST(RiskSweep, ReportsStandardErrorsOverTheEpisodes) {
  auto loaded = load_policy(flat_checkpoint());
  // an untrained robot, pushed and randomised for 3 s: about half of the old model's fall (the
  // URDF's robot on its damped actuator network stands through it)
  loaded.config.locomotion.robot = "anymal_c_like";
  loaded.config.locomotion.control.actuator = "pd";
  loaded.config.locomotion.episode_length = 3.0;
  loaded.config.locomotion.eval_randomize = true;
  const int n = 100;
  const auto rows = risk_sweep(loaded, {0.0}, n, 3);
  ASSERT_EQ(rows.size(), 1u);
  const RiskSweepRow& r = rows[0];
  const auto se = [&](const std::string& name) {
    for (const auto& [key, value] : r.standard_errors)
      if (key == name) return value;
    return -1.0;
  };
  // falls are 0 / 1 per episode: the standard error of their mean is sqrt(p (1 - p) / (n - 1))
  const double p = r.fall_rate;
  ASSERT_GT(p, 0.0);
  ASSERT_LT(p, 1.0);
  EXPECT_NEAR(se("fall_rate"), std::sqrt(p * (1 - p) / (n - 1)), 1e-9);
  EXPECT_GT(se("mean_return"), 0.0);
  EXPECT_GT(se("lin_vel_error"), 0.0);
  const auto json = nlohmann::json::parse(to_json(rows));
  EXPECT_DOUBLE_EQ(json[0]["fall_rate_se"].get<double>(), se("fall_rate"));
}

}  // namespace
}  // namespace dppo
