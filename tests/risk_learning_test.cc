// End to end: the real `dppo train` on the shipped risky_bridge config must make beta decide the
// route. It exercises the whole learning core at once (quantile critic, energy loss, SR(lambda)
// targets, Wang distortion inside GAE, beta-conditioned actor); a sign error or a distortion that
// stopped reaching the advantages leaves every beta on the same route. The longest test of the
// suite: about 4 minutes on one core.
#include <gtest/gtest.h>

#include <filesystem>

#include "dppo/eval/risk_sweep.h"
#include "support/cli_run.h"

namespace dppo {
namespace {

TEST(RiskLearning, BetaDecidesTheRouteOnRiskyBridge) {
  const auto dir = std::filesystem::temp_directory_path() / "dppo_risk_learning";
  std::filesystem::remove_all(dir);
  const auto trained = testing::run_cli("train --config " DPPO_SOURCE_DIR
                                        "/configs/risky_bridge_wang.toml --threads 1 --out " +
                                        dir.string());
  ASSERT_EQ(trained.exit_code, 0) << trained.output;

  auto loaded = load_policy(dir / "latest.pt");
  const auto rows = risk_sweep(loaded, {-1.5, 0.0, 1.5}, 500, 1);
  const auto& seeking = rows[0];
  const auto& neutral = rows[1];
  const auto& averse = rows[2];  // wang: beta > 0 is risk-averse
  EXPECT_GE(seeking.task_metric("took_bridge"), 0.8);
  EXPECT_LE(averse.task_metric("took_bridge"), 0.2);
  EXPECT_GT(seeking.fall_rate, neutral.fall_rate);
  EXPECT_GT(neutral.fall_rate, averse.fall_rate);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dppo
