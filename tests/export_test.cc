#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>
#include <onnx/checker.h>
#include <onnx/onnx_pb.h>
#include <sys/stat.h>
#include <torch/script.h>
#include <torch/torch.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "dppo/config/make_algorithm.h"
#include "dppo/export/exported_policy.h"
#include "dppo/runtime/policy_runtime.h"
#include "dppo/tasks/locomotion/observation.h"
#include "dppo/tasks/locomotion/robot.h"
#include "dppo/util/json.h"

namespace dppo {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kObs = 6, kActions = 3, kBetaColumn = 2, kQuantiles = 5, kRows = 16;

// One directory per test: ctest runs tests in parallel processes.
fs::path temp_dir() {
  const auto* info = testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "_" + info->name();
  std::replace(name.begin(), name.end(), '/', '_');
  const auto dir = fs::temp_directory_path() / "dppo_export_test" / name;
  fs::create_directories(dir);
  return dir;
}

// A policy with random weights and normaliser statistics, saved and reloaded like a trained one.
LoadedPolicy random_policy(const std::string& activation,
                           AlgorithmKind algorithm = AlgorithmKind::kPpo,
                           const std::string& task = "risky_bridge") {
  torch::manual_seed(5);
  TrainConfig config;
  config.task = task;
  config.algorithm = algorithm;
  config.policy.activation = activation;
  config.policy.actor_hidden = {37,
                                16};  // the runtime's kernels: full vectors, tails, 4-row blocks
  config.policy.critic_hidden = {24};
  config.critic.num_quantiles = kQuantiles;
  config.sac.action_limit = 2.5;
  config.sac.replay_size = 64;
  EnvSpec spec;
  spec.num_obs = kObs, spec.num_actions = kActions, spec.beta_column = kBetaColumn;
  const auto trained = make_algorithm(config, spec, 1);
  trained->policy()->update_normalizer(torch::randn({256, kObs}) * 2.0 + 0.5);
  const auto path = temp_dir() / ("policy_" + activation + ".pt");
  save_checkpoint(path, config, *trained, {});
  return load_policy(path);
}

struct Inputs {
  torch::Tensor obs;   // [rows, kObs - 1], beta left out
  torch::Tensor beta;  // [rows, 1]
  torch::Tensor full() const {
    return torch::cat({obs.slice(1, 0, kBetaColumn), beta, obs.slice(1, kBetaColumn)}, 1);
  }
};

Inputs random_inputs() {
  Inputs in{torch::randn({kRows, kObs - 1}) * 3, torch::empty({kRows, 1})};
  const std::vector<float> betas = {-1.5f, -0.5f, 0.f, 0.7f, 1.5f};
  for (int64_t r = 0; r < kRows; ++r) in.beta[r][0] = betas[r % betas.size()];
  return in;
}

void expect_close(const torch::Tensor& a, const torch::Tensor& b, const std::string& what) {
  ASSERT_EQ(a.sizes(), b.sizes()) << what;
  const double error = (a - b).abs().max().item<double>();
  EXPECT_LT(error, 1e-5) << what << ": max abs difference " << error;
}

// Runs an evaluator program on the inputs (format of tests/support/onnx_eval.js), returns its
// outputs.
std::map<std::string, torch::Tensor> run_evaluator(const std::string& program,
                                                   const fs::path& model, const Inputs& in) {
  const auto input = temp_dir() / "onnx_in.txt", output = temp_dir() / "onnx_out.txt";
  std::ofstream file(input);
  file.precision(9);
  file << kRows << " " << kObs - 1 << "\n";
  for (int64_t r = 0; r < kRows; ++r) {
    for (int64_t c = 0; c < kObs - 1; ++c) file << in.obs[r][c].item<float>() << " ";
    file << in.beta[r][0].item<float>() << "\n";
  }
  file.close();
  const std::string command =
      program + " " + model.string() + " " + input.string() + " " + output.string();
  EXPECT_EQ(std::system(command.c_str()), 0)
      << "evaluator failed (scripts/install-deps.sh installs it): " << command;
  std::map<std::string, torch::Tensor> outputs;
  std::ifstream result(output);
  for (std::string line; std::getline(result, line);) {
    std::istringstream words(line);
    std::string name;
    int64_t rows, cols;
    words >> name >> rows >> cols;
    std::vector<float> values(rows * cols);
    for (auto& v : values) words >> v;
    outputs[name] = torch::tensor(values).reshape({rows, cols});
  }
  return outputs;
}

// The dependency-free runtime's actions for the inputs, one row at a time, with `kernel`.
torch::Tensor runtime_actions(const fs::path& file, const Inputs& in, runtime::Kernel kernel) {
  auto policy = runtime::Policy::load(file.string());
  policy.use_kernel(kernel);
  auto actions = torch::empty({kRows, kActions});
  for (int64_t r = 0; r < kRows; ++r) {
    const auto row = in.obs[r].contiguous();
    policy.act(row.data_ptr<float>(), in.beta[r][0].item<float>(), actions[r].data_ptr<float>());
  }
  return actions;
}

// The runtime's actions with every kernel this CPU runs (the portable one at least) are the
// reference's.
void expect_runtime_close(const fs::path& file, const Inputs& in, const torch::Tensor& reference) {
  using runtime::Kernel;
  for (const Kernel kernel : {Kernel::kPortable, Kernel::kAvx2, Kernel::kAvx512}) {
    if (!runtime::cpu_runs(kernel)) continue;
    expect_close(runtime_actions(file, in, kernel), reference,
                 "runtime action, kernel " + std::to_string(static_cast<int>(kernel)));
  }
}

class ExportParity : public testing::TestWithParam<std::string> {};

TEST_P(ExportParity, LibTorchTorchScriptOnnxAndRuntimeAgree) {
  LoadedPolicy loaded = random_policy(GetParam());
  const ExportedPolicy exported = extract_policy(loaded, /*with_critic=*/true);
  const auto dir = temp_dir();
  const auto ts = dir / "policy.ts", onnx_path = dir / "policy.onnx", rt = dir / "policy.bin";
  write_torchscript(exported, ts.string());
  write_onnx(exported, onnx_path.string());
  ExportedPolicy actor_only = exported;
  actor_only.critic.clear();
  write_runtime_file(actor_only, rt.string());

  const Inputs in = random_inputs();
  torch::NoGradGuard no_grad;
  const auto normalised = loaded.policy->normalize(in.full());
  const auto reference = loaded.policy->deterministic_action(normalised);
  const auto reference_quantiles = loaded.policy->critic_values(normalised);

  // TorchScript, reloaded from the file
  auto module = torch::jit::load(ts.string());
  expect_close(module.forward({in.obs, in.beta}).toTensor(), reference, "torchscript action");
  expect_close(module.get_method("quantiles")({in.obs, in.beta}).toTensor(), reference_quantiles,
               "torchscript quantiles");

  // TorchScript in Python
  const auto python = run_evaluator(
      "/usr/bin/python3 " DPPO_SOURCE_DIR "/tests/support/torchscript_eval.py", ts, in);
  ASSERT_TRUE(python.count("action") && python.count("quantiles"));
  expect_close(python.at("action"), reference, "python torchscript action");
  expect_close(python.at("quantiles"), reference_quantiles, "python torchscript quantiles");

  // the dependency-free runtime
  ASSERT_EQ(runtime::Policy::load(rt.string()).num_inputs(), kObs - 1);
  expect_runtime_close(rt, in, reference);

  // ONNX: the checker accepts the file, and onnxruntime computes the same outputs
  onnx::ModelProto model;
  std::ifstream model_file(onnx_path, std::ios::binary);
  ASSERT_TRUE(model.ParseFromIstream(&model_file));
  EXPECT_NO_THROW(onnx::checker::check_model(model));
  bool has_sign_convention = false;
  for (const auto& entry : model.metadata_props()) {
    has_sign_convention |= entry.key() == "sign_convention" && !entry.value().empty();
  }
  EXPECT_TRUE(has_sign_convention);
  const auto outputs =
      run_evaluator("NODE_PATH=" DPPO_SOURCE_DIR "/.deps/node/node_modules node " DPPO_SOURCE_DIR
                    "/tests/support/onnx_eval.js",
                    onnx_path, in);
  ASSERT_TRUE(outputs.count("action") && outputs.count("quantiles"));
  expect_close(outputs.at("action"), reference, "onnx action");
  expect_close(outputs.at("quantiles"), reference_quantiles, "onnx quantiles");
}

INSTANTIATE_TEST_SUITE_P(Activations, ExportParity, testing::Values("elu", "relu", "tanh"));

// A DSAC actor: the mean head of its two-headed last layer, squashed by action_limit * tanh.
TEST(ExportSquashed, DsacActorAgreesInLibTorchTorchScriptOnnxAndRuntime) {
  LoadedPolicy loaded = random_policy("elu", AlgorithmKind::kDsac);
  EXPECT_THROW(extract_policy(loaded, /*with_critic=*/true), std::runtime_error);
  const ExportedPolicy exported = extract_policy(loaded, /*with_critic=*/false);
  ASSERT_EQ(exported.actor.back().outputs, kActions);
  const auto dir = temp_dir();
  const auto ts = dir / "policy.ts", onnx_path = dir / "policy.onnx", rt = dir / "policy.bin";
  write_torchscript(exported, ts.string());
  write_onnx(exported, onnx_path.string());
  write_runtime_file(exported, rt.string());

  const Inputs in = random_inputs();
  torch::NoGradGuard no_grad;
  const auto reference = loaded.policy->deterministic_action(loaded.policy->normalize(in.full()));
  EXPECT_LE(reference.abs().max().item<double>(), 2.5);
  EXPECT_GT(reference.abs().max().item<double>(), 0.5);  // not all near 0: the tanh is exercised
  expect_close(torch::jit::load(ts.string()).forward({in.obs, in.beta}).toTensor(), reference,
               "torchscript action");
  expect_runtime_close(rt, in, reference);
  const auto onnx =
      run_evaluator("NODE_PATH=" DPPO_SOURCE_DIR "/.deps/node/node_modules node " DPPO_SOURCE_DIR
                    "/tests/support/onnx_eval.js",
                    onnx_path, in);
  ASSERT_TRUE(onnx.count("action"));
  expect_close(onnx.at("action"), reference, "onnx action");
}

std::vector<uint8_t> runtime_bytes() {
  ExportedPolicy exported = extract_policy(random_policy("elu"), false);
  const auto path = temp_dir() / "fuzz.bin";
  write_runtime_file(exported, path.string());
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

std::string load_error(const std::vector<uint8_t>& bytes) {
  try {
    runtime::Policy::from_bytes(bytes);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(RuntimeLoader, RejectsTruncatedCorruptedAndWrongVersionFiles) {
  const auto good = runtime_bytes();
  EXPECT_EQ(load_error(good), "");
  auto truncated = good;
  truncated.resize(good.size() - 7);
  EXPECT_NE(load_error(truncated).find("truncated"), std::string::npos) << load_error(truncated);
  auto corrupted = good;
  corrupted[good.size() / 2] ^= 0x40;
  EXPECT_NE(load_error(corrupted).find("checksum"), std::string::npos);
  auto version = good;
  version[8] = 4;  // version field, then a valid checksum: still refused
  const uint32_t sum = runtime::fnv1a(version.data(), version.size() - 4);
  std::memcpy(version.data() + version.size() - 4, &sum, 4);
  EXPECT_NE(load_error(version).find("version 4"), std::string::npos) << load_error(version);
  EXPECT_NE(load_error({'x', 'y'}).find("magic"), std::string::npos);
}

// The runtime file and the ONNX model carry what a robot integrator needs: the beta range (a beta
// outside it is reported), the joint order and an observation layout whose sizes add up to the
// rough task's observation.
TEST(ExportMetadata, RuntimeAndOnnxCarryTheBetaRangeAndTheRobotsDeployment) {
  const LoadedPolicy loaded = random_policy("elu", AlgorithmKind::kPpo, "locomotion_rough");
  const ExportedPolicy exported = extract_policy(loaded, false);
  const auto bin = temp_dir() / "policy.bin", onnx_file = temp_dir() / "policy.onnx";
  write_runtime_file(exported, bin.string());
  write_onnx(exported, onnx_file.string());
  const auto policy = runtime::Policy::load(bin.string());
  const BetaRange range = loaded.config.risk.range();
  ASSERT_TRUE(policy.has_beta_range());
  EXPECT_FLOAT_EQ(policy.beta_min(), range.min);
  EXPECT_FLOAT_EQ(policy.beta_max(), range.max);
  EXPECT_TRUE(policy.in_beta_range(0.f));
  EXPECT_FALSE(policy.in_beta_range(range.max + 0.5f));
  const Json metadata = Json::parse(policy.metadata());
  EXPECT_EQ(metadata["task"], "locomotion_rough");
  const Json& robot = metadata["deployment"];
  ASSERT_EQ(robot["joint_order"].size(), kNumJoints);
  EXPECT_EQ(robot["joint_order"][2], "LF_KFE");
  EXPECT_DOUBLE_EQ(robot["default_joint_pos"][1].get<double>(), default_joint_angles()[1]);
  EXPECT_DOUBLE_EQ(robot["control_dt"].get<double>(), 0.02);
  int columns = 0;
  for (const auto& part : robot["observation"]) columns += part["size"].get<int>();
  EXPECT_EQ(columns, locomotion_num_obs(true));
  EXPECT_EQ(robot["observation"].back()["name"], "beta");
  onnx::ModelProto model;
  std::ifstream file(onnx_file, std::ios::binary);
  ASSERT_TRUE(model.ParseFromIstream(&file));
  std::string deployment;
  for (const auto& entry : model.metadata_props()) {
    if (entry.key() == "deployment") deployment = entry.value();
  }
  EXPECT_EQ(Json::parse(deployment), robot);
}

TEST(RuntimeLoader, RejectsNonFiniteOrHugeNormalisersWithAValidChecksum) {
  const auto path = temp_dir() / "normaliser.bin";
  for (const float bad : {std::nanf(""), std::numeric_limits<float>::infinity(), 1e38f}) {
    for (const bool in_scale : {false, true}) {
      ExportedPolicy exported = extract_policy(random_policy("elu"), false);
      (in_scale ? exported.scale : exported.mean)[3] = bad;
      write_runtime_file(exported, path.string());  // written with a valid checksum
      try {
        runtime::Policy::load(path.string());
        ADD_FAILURE() << "loaded a normaliser holding " << bad;
      } catch (const std::runtime_error& e) {
        const std::string expected = in_scale ? "normaliser scale [3]" : "normaliser mean [3]";
        EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      }
    }
  }
  // a directory or a FIFO is refused by name before it is opened
  for (const auto& special : {temp_dir(), temp_dir() / "policy.fifo"}) {
    if (special.extension() == ".fifo") {
      std::filesystem::remove(special);
      ASSERT_EQ(mkfifo(special.c_str(), 0600), 0);
    }
    try {
      runtime::Policy::load(special.string());
      ADD_FAILURE() << special;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(special.string()), std::string::npos) << e.what();
    }
  }
}

TEST(RuntimeLoader, FuzzedFilesAreRejectedWithoutCrashing) {
  const auto good = runtime_bytes();
  std::mt19937 rng(123);
  int tried = 0, rejected = 0;
  for (int i = 0; i < 20000; ++i, ++tried) {
    auto bytes = good;
    switch (rng() % 4) {
      case 0:
        bytes.resize(rng() % bytes.size());
        break;  // truncate
      case 1:   // flip bytes
        for (int k = 0, n = 1 + rng() % 8; k < n; ++k)
          bytes[rng() % bytes.size()] ^= 1 + rng() % 255;
        break;
      case 2: {  // overwrite a header word and repair the checksum, to reach the header checks
        const size_t word = 8 + 4 * (rng() % 8);
        const uint32_t value = rng() % 4 == 0 ? rng() : rng() % 70000;
        std::memcpy(bytes.data() + word, &value, 4);
        const uint32_t sum = runtime::fnv1a(bytes.data(), bytes.size() - 4);
        std::memcpy(bytes.data() + bytes.size() - 4, &sum, 4);
        break;
      }
      default:  // random garbage of random length
        bytes.resize(rng() % 512);
        for (auto& b : bytes) b = rng();
    }
    const bool same = bytes == good;
    const std::string error = load_error(bytes);
    if (!same) {
      rejected += !error.empty();
      // a changed header word can in rare cases describe another valid model: then it must run
      if (error.empty()) {
        auto policy = runtime::Policy::from_bytes(bytes);
        std::vector<float> obs(policy.num_inputs(), 0.5f), action(policy.num_actions());
        policy.act(obs.data(), 0.f, action.data());
      }
    }
  }
  std::cout << "runtime loader fuzz: " << tried << " inputs, " << rejected << " rejected\n";
  EXPECT_GT(rejected, tried * 9 / 10);
}

}  // namespace
}  // namespace dppo
