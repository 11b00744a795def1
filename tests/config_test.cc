#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "dppo/config/config_file.h"
#include "dppo/config/make_algorithm.h"
#include "dppo/play/timeline.h"

namespace dppo {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, ReadsKeysIntoTheStructs) {
  TrainConfig c;
  apply_config_text(c,
                    "seed = 7\n[ppo]\nlearning_rate = 3e-4\nepochs = 2\n[critic]\nloss = "
                    "\"quantile_huber\"\n[policy]\nactor_hidden = [32, 16]\n",
                    "a.toml");
  EXPECT_EQ(c.seed, 7u);
  EXPECT_DOUBLE_EQ(c.ppo.learning_rate, 3e-4);
  EXPECT_EQ(c.ppo.epochs, 2);
  EXPECT_EQ(c.critic.loss, ValueLoss::kQuantileHuber);
  EXPECT_EQ(c.policy.actor_hidden, (std::vector<int>{32, 16}));
}

TEST(Config, UnknownKeyNamesFileKeyAndSuggestion) {
  TrainConfig c;
  const auto e = error_of([&] { apply_config_text(c, "[ppo]\nlearning_rat = 1e-3\n", "x.toml"); });
  EXPECT_NE(e.find("x.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("'ppo.learning_rat'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'ppo.learning_rate'"), std::string::npos) << e;
}

TEST(Config, WrongTypeNamesFileAndKey) {
  TrainConfig c;
  const auto e = error_of([&] { apply_config_text(c, "[ppo]\nepochs = \"five\"\n", "y.toml"); });
  EXPECT_NE(e.find("y.toml:2: key 'ppo.epochs': expected an integer"), std::string::npos) << e;
  const auto f = error_of([&] { apply_config_text(c, "[ppo]\nepochs = 2.5\n", "y.toml"); });
  EXPECT_NE(f.find("expected an integer"), std::string::npos) << f;
}

TEST(Config, OutOfRangeAndBadChoiceNameTheKey) {
  TrainConfig c;
  const auto e = error_of([&] { apply_config_text(c, "[ppo]\ngamma = 1.5\n", "z.toml"); });
  EXPECT_NE(e.find("z.toml:2: key 'ppo.gamma': value 1.5 is out of range [0, 1]"),
            std::string::npos)
      << e;
  const auto f = error_of([&] { apply_config_text(c, "[risk]\nmetric = \"wong\"\n", "z.toml"); });
  EXPECT_NE(f.find("key 'risk.metric': 'wong' is not one of"), std::string::npos) << f;
}

TEST(Config, InvalidTomlNamesFileAndLine) {
  TrainConfig c;
  const auto e = error_of([&] { apply_config_text(c, "seed = 1\n[ppo\n", "w.toml"); });
  EXPECT_NE(e.find("w.toml:2: invalid TOML"), std::string::npos) << e;
}

// toml++ 3.3 reaches undefined behaviour on these (found by fuzz/config_fuzz.cc; upstream #190
// and #295): refused, naming the file and line, before toml++ sees them
TEST(Config, NonAsciiTextIsRefusedBeforeTomlParsesIt) {
  TrainConfig c;
  for (const std::string text :
       {"seed = 1\nki\xce\x89"
        "d = 2\n",
        "seed = 1\n\xcc\xaa", "s = \"\"\"\\\n\xc2\xa7\"\"\"\n", "seed = 1\n# \xce\xb2 range\n"}) {
    const auto e = error_of([&] { apply_config_text(c, text, "u.toml"); });
    EXPECT_NE(e.find("u.toml:2: a non-ASCII character"), std::string::npos) << e;
  }
  const auto e = error_of([&] { apply_override(c, "task=\xce\xb2"); });
  EXPECT_NE(e.find("--set:1: a non-ASCII character"), std::string::npos) << e;
}

TEST(Config, MissingFileIsNamed) {
  TrainConfig c;
  const auto e = error_of([&] { apply_config_file(c, "/nonexistent/run.toml"); });
  EXPECT_NE(e.find("/nonexistent/run.toml"), std::string::npos) << e;
}

TEST(Config, OverridesTakeTomlValuesAndBareWords) {
  TrainConfig c;
  apply_override(c, "risk.metric=cvar");
  apply_override(c, "critic.sr_lambda=0.95");
  apply_override(c, "risk.beta_range=[0.1, 0.9]");
  EXPECT_EQ(c.risk.metric, RiskMetric::kCvar);
  EXPECT_DOUBLE_EQ(c.critic.sr_lambda, 0.95);
  EXPECT_EQ(c.risk.beta_range, (std::vector<double>{0.1, 0.9}));
  const auto e = error_of([&] { apply_override(c, "ppo.nope=1"); });
  EXPECT_NE(e.find("--set: key 'ppo.nope'"), std::string::npos) << e;
  EXPECT_FALSE(error_of([&] { apply_override(c, "novalue"); }).empty());
}

TEST(Config, BetaRangeIsCheckedAgainstTheMetric) {
  TrainConfig c;
  c.risk.metric = RiskMetric::kCvar;
  c.risk.beta_range = {-0.5, 1.0};
  const auto e = error_of([&] { validate(c); });
  EXPECT_NE(e.find("risk.beta_range"), std::string::npos) << e;
  c.risk.beta_range = {};
  EXPECT_NO_THROW(validate(c));
}

TEST(Config, TomlRoundTripReproducesTheConfig) {
  TrainConfig c;
  c.seed = 99;
  c.critic.loss = ValueLoss::kQuantileL1;
  c.policy.critic_hidden = {7, 5, 3};
  c.risk.beta_range = {-1.0, 0.25};
  c.ppo.learning_rate = 1.2345e-4;
  TrainConfig back;
  apply_config_text(back, to_toml(c), "roundtrip");
  EXPECT_EQ(to_toml(back), to_toml(c));
  EXPECT_EQ(back.seed, 99u);
  EXPECT_EQ(back.policy.critic_hidden, c.policy.critic_hidden);
  EXPECT_DOUBLE_EQ(back.ppo.learning_rate, 1.2345e-4);
}

TEST(Config, CrossKeyChecksNameTheKey) {
  TrainConfig c;
  c.risk.beta_range = {-std::numeric_limits<double>::infinity(), 1.0};
  EXPECT_NE(error_of([&] { validate(c); }).find("'risk.beta_range'"), std::string::npos);
  c.risk.beta_range = {};
  c.env.num_envs = 16, c.runner.steps_per_env = 8, c.ppo.minibatches = 129;
  EXPECT_NE(
      error_of([&] { validate(c); }).find("'ppo.minibatches': 129 minibatches of a rollout of 128"),
      std::string::npos);
  c.ppo.minibatches = 128;
  EXPECT_NO_THROW(validate(c));
  EXPECT_NE(error_of([&] { apply_override(c, "runner.iterations=0"); }).find("out of range [1,"),
            std::string::npos);
}

TEST(Config, TomlHoldsTheSectionsTheTaskAndAlgorithmUse) {
  TrainConfig c;
  c.task = "locomotion_rough";
  const std::string used = to_toml(c);
  EXPECT_NE(used.find("[locomotion]"), std::string::npos);
  EXPECT_NE(used.find("[ppo]"), std::string::npos);
  for (const char* other : {"\n[risky_bridge]\n", "\n[pendulum]\n", "\n[sac]\n"}) {
    EXPECT_EQ(used.find(other), std::string::npos) << other;
    EXPECT_NE(to_toml(c, TomlSections::kAll).find(other), std::string::npos) << other;
  }
  c.task = "pendulum", c.algorithm = AlgorithmKind::kSac;
  const std::string sac = to_toml(c);
  EXPECT_NE(sac.find("\n[sac]\n"), std::string::npos);
  EXPECT_NE(sac.find("\n[pendulum]\n"), std::string::npos);
  EXPECT_EQ(sac.find("\n[locomotion]\n"), std::string::npos);
  EXPECT_EQ(sac.find("\n[ppo]\n"), std::string::npos);  // SAC and DSAC read [sac] alone
  TrainConfig back;                                     // what a run's config.toml reads back to
  apply_config_text(back, sac, "run/config.toml");
  EXPECT_EQ(to_toml(back, TomlSections::kAll), to_toml(c, TomlSections::kAll));
}

TEST(Config, TheDiscountIsTheAlgorithms) {  // what calibration and play compare returns with
  TrainConfig c;
  c.ppo.gamma = 0.5, c.sac.gamma = 0.9;
  EXPECT_EQ(discount(c), 0.5);
  for (const auto kind : {AlgorithmKind::kSac, AlgorithmKind::kDsac}) {
    c.algorithm = kind;
    EXPECT_EQ(discount(c), 0.9);
  }
}

// toml++'s formatter wrote such a value as a multi-line literal string that did not read back
// (found by fuzz/config_fuzz.cc)
TEST(Config, AnyStringValueRoundTrips) {
  TrainConfig c;
  c.task = "a\nb'''''f'''\"q\\\x01";
  TrainConfig back;
  apply_config_text(back, to_toml(c), "written.toml");
  EXPECT_EQ(back.task, c.task);
}

TEST(Config, ShippedConfigsAreValid) {  // a method's file on each terrain's
  const std::filesystem::path configs = DPPO_SOURCE_DIR "/configs";
  int methods = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(configs)) {
    if (entry.path().extension() != ".toml") continue;
    const auto folder = entry.path().parent_path().filename();
    if (folder == "routes") continue;  // navigation_test.cc's
    if (folder == "timelines") {       // the viewer's and the recorder's
      EXPECT_NO_THROW(load_timeline(entry.path().string())) << entry.path();
      continue;
    }
    const bool method = folder == "methods";
    methods += method;
    for (const char* terrain : {"locomotion_flat.toml", "locomotion_rough.toml"}) {
      TrainConfig c;
      EXPECT_NO_THROW({
        if (method) apply_config_file(c, (configs / terrain).string());
        apply_config_file(c, entry.path().string());
        validate(c);
      }) << entry.path()
         << (method ? std::string(" on ") + terrain : "");
      if (!method) break;
    }
  }
  EXPECT_GE(methods, 11);  // the rows of docs/variants.md
}

void write(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

TEST(Config, ABaseFileIsAppliedFirstRelativeToTheFile) {
  const auto dir = std::filesystem::temp_directory_path() / "dppo_config_base";
  std::filesystem::remove_all(dir);
  write(dir / "base.toml", "seed = 7\n[ppo]\ngamma = 0.5\nlambda = 0.6\n");
  write(dir / "variants/mid.toml", "base = \"../base.toml\"\n[ppo]\nlambda = 0.7\n");
  write(dir / "variants/leaf.toml", "base = \"mid.toml\"\nseed = 9\n");
  TrainConfig c;
  apply_config_file(c, (dir / "variants/leaf.toml").string());
  EXPECT_EQ(c.seed, 9u);                // the file over its base
  EXPECT_DOUBLE_EQ(c.ppo.lambda, 0.7);  // the middle over the first base
  EXPECT_DOUBLE_EQ(c.ppo.gamma, 0.5);   // the first base where nothing overrides it
  write(dir / "loop.toml", "base = \"loop.toml\"\n");
  EXPECT_NE(error_of([&] {
              apply_config_file(c, (dir / "loop.toml").string());
            }).find("key 'base': more than 8 nested bases"),
            std::string::npos);
  write(dir / "number.toml", "base = 3\n");
  EXPECT_NE(error_of([&] {
              apply_config_file(c, (dir / "number.toml").string());
            }).find("number.toml: key 'base': expected the path"),
            std::string::npos);
  write(dir / "missing.toml", "base = \"nowhere.toml\"\n");
  EXPECT_NE(error_of([&] {
              apply_config_file(c, (dir / "missing.toml").string());
            }).find("nowhere.toml: cannot open: No such file"),
            std::string::npos);
}

TEST(Config, AListOfBasesIsAppliedInOrder) {  // a terrain and a method, composed
  const auto dir = std::filesystem::temp_directory_path() / "dppo_config_bases";
  std::filesystem::remove_all(dir);
  write(dir / "terrain.toml", "seed = 7\n[ppo]\ngamma = 0.5\nlambda = 0.6\n");
  write(dir / "methods/method.toml", "[ppo]\nlambda = 0.8\n[critic]\nnum_quantiles = 50\n");
  write(dir / "runs/both.toml",
        "base = [\"../terrain.toml\", \"../methods/method.toml\"]\nseed = 9\n");
  TrainConfig c;
  apply_config_file(c, (dir / "runs/both.toml").string());
  EXPECT_EQ(c.seed, 9u);                  // the file over its bases
  EXPECT_DOUBLE_EQ(c.ppo.lambda, 0.8);    // the second base over the first
  EXPECT_DOUBLE_EQ(c.ppo.gamma, 0.5);     // the first where the second is silent
  EXPECT_EQ(c.critic.num_quantiles, 50);  // the second's own key
  for (const char* bad : {"base = []\n", "base = [\"../terrain.toml\", 3]\n"}) {
    write(dir / "runs/bad.toml", bad);
    EXPECT_NE(error_of([&] {
                apply_config_file(c, (dir / "runs/bad.toml").string());
              }).find("bad.toml: key 'base': expected the path of a config file or a list"),
              std::string::npos)
        << bad;
  }
}

TEST(Config, OffPolicyAlgorithmsNeedTheirCriticKind) {
  TrainConfig c;
  c.algorithm = AlgorithmKind::kSac;  // the default critic is quantile
  EXPECT_NE(error_of([&] { validate(c); }).find("'critic.kind': algorithm = \"sac\" needs"),
            std::string::npos);
  c.critic.kind = CriticKind::kExpected;
  EXPECT_EQ(error_of([&] { validate(c); }), "");
  c.algorithm = AlgorithmKind::kDsac;
  EXPECT_NE(error_of([&] { validate(c); }).find("needs critic.kind = \"quantile\""),
            std::string::npos);
}

}  // namespace
}  // namespace dppo
