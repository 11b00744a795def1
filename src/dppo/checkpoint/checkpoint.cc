#include "dppo/checkpoint/checkpoint.h"

#include <sstream>
#include <stdexcept>

#include "dppo/config/config_file.h"
#include "dppo/util/files.h"

namespace dppo {

namespace {

constexpr int64_t kFormatVersion = 1;

torch::Tensor shape_tensor(const PolicyShape& s) {
  return torch::tensor({s.num_obs, s.num_actions, s.beta_column, s.critic_outputs}, torch::kLong);
}

torch::Tensor read_tensor(torch::serialize::InputArchive& archive, const std::string& key) {
  torch::Tensor t;
  archive.read(key, t);
  return t;
}

// The policy's shape; "action_limit" is absent in checkpoints written before SAC existed.
PolicyShape read_shape(torch::serialize::InputArchive& archive) {
  const auto t = read_tensor(archive, "shape");
  if (t.dtype() != torch::kLong || t.numel() != 4) throw ContentError("'shape' is not 4 integers");
  PolicyShape shape{t[0].item<int64_t>(), t[1].item<int64_t>(), t[2].item<int64_t>(),
                    t[3].item<int64_t>()};
  torch::Tensor limit;
  if (archive.try_read("action_limit", limit)) shape.action_limit = limit.item<double>();
  const auto within = [](int64_t x, int64_t lo, int64_t hi) { return x >= lo && x <= hi; };
  if (!within(shape.num_obs, 1, 1 << 20) || !within(shape.num_actions, 1, 1 << 12) ||
      !within(shape.beta_column, -1, shape.num_obs - 1) ||
      !within(shape.critic_outputs, 1, 1 << 16) ||
      !(shape.action_limit >= 0 && shape.action_limit < 1e6)) {
    throw ContentError("'shape' / 'action_limit' out of range");
  }
  return shape;
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

// A sealed file holds what some dppo wrote, yet its content may not fit this build (or was
// re-sealed by hand): LibTorch's errors and the content checks are reported against the file,
// never as a crash or a LibTorch backtrace.
template <typename Read>
auto reading(const std::filesystem::path& path, Read&& read) {
  try {
    return read();
  } catch (const c10::Error& e) {
    throw std::runtime_error(path.string() + ": unreadable checkpoint content (" +
                             first_line(e.what_without_backtrace()) + ")");
  } catch (const ContentError& e) {
    throw std::runtime_error(path.string() + ": checkpoint content does not fit: " + e.what());
  }
}

// Checkpoints are sealed (util/files.h): a damaged file is rejected before LibTorch parses any
// of it. Files written before seals existed (a bare LibTorch zip) are refused: 2 of 18 damaged
// ones loaded and changed results silently.
std::string read_checkpoint_file(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error(path.string() + ": checkpoint not found");
  }
  return read_regular_file(path);
}

void open_archive(torch::serialize::InputArchive& archive, std::string bytes,
                  const std::filesystem::path& path) {
  if (bytes.rfind("PK", 0) == 0) {  // damage in it could change results unnoticed
    throw std::runtime_error(path.string() +
                             ": unsealed checkpoint (a bare LibTorch zip, written before dppo "
                             "sealed checkpoints): refused, its damage cannot be detected");
  }
  if (!is_sealed(bytes)) {
    throw std::runtime_error(path.string() + ": not a dppo checkpoint (no DPPOSEAL header)");
  }
  bytes = unseal(bytes, path);
  try {
    archive.load_from(bytes.data(), bytes.size());
  } catch (const c10::Error& e) {
    throw std::runtime_error(path.string() + ": not a dppo checkpoint (cannot read archive)");
  }
  torch::Tensor version;
  const bool supported = reading(path, [&] {
    return archive.try_read("format_version", version) && version.numel() == 1 &&
           version.item<int64_t>() == kFormatVersion;
  });
  if (!supported) {
    throw std::runtime_error(path.string() + ": unsupported checkpoint format (expected version " +
                             std::to_string(kFormatVersion) + ")");
  }
}

TrainConfig read_config(torch::serialize::InputArchive& archive,
                        const std::filesystem::path& path) {
  c10::IValue text;
  archive.read("config", text);
  return read_saved_config_text(text.toStringRef(), path.string() + " (embedded config)");
}

TrainingState read_state(torch::serialize::InputArchive& archive) {
  TrainingState state{read_tensor(archive, "iteration").item<int64_t>(),
                      read_tensor(archive, "total_steps").item<int64_t>(),
                      read_tensor(archive, "elapsed_seconds").item<double>(),
                      {}};
  if (state.iteration < 0 || state.total_steps < 0 || !(state.elapsed_seconds >= 0)) {
    throw ContentError("negative or non-finite 'iteration' / 'total_steps' / 'elapsed_seconds'");
  }
  torch::Tensor env_state;  // absent in checkpoints written before it existed
  if (archive.try_read("env_state", env_state)) {
    env_state = env_state.to(torch::kLong).contiguous();
    const auto* values = env_state.data_ptr<int64_t>();
    state.env_state.assign(values, values + env_state.numel());
  }
  return state;
}

}  // namespace

void save_checkpoint(const std::filesystem::path& path, const TrainConfig& config,
                     Algorithm& algorithm, const TrainingState& state) {
  torch::serialize::OutputArchive archive;
  archive.write("format_version", torch::tensor(kFormatVersion));
  archive.write("config", c10::IValue(to_toml(config)));
  archive.write("shape", shape_tensor(algorithm.policy()->shape()));
  archive.write("action_limit",
                torch::tensor(algorithm.policy()->shape().action_limit, torch::kFloat64));
  algorithm.save(archive);
  archive.write("iteration", torch::tensor(state.iteration));
  archive.write("total_steps", torch::tensor(state.total_steps));
  archive.write("elapsed_seconds", torch::tensor(state.elapsed_seconds, torch::kFloat64));
  archive.write("env_state",
                torch::tensor(at::ArrayRef<int64_t>(state.env_state), torch::kLong).clone());
  std::ostringstream bytes;
  archive.save_to(bytes);
  write_file_atomically(path, seal(bytes.str()));
}

TrainingState restore_checkpoint(const std::filesystem::path& path, Algorithm& algorithm) {
  return restore_checkpoint(read_checkpoint_file(path), path, algorithm);
}

TrainingState restore_checkpoint(const std::string& bytes, const std::filesystem::path& path,
                                 Algorithm& algorithm) {
  torch::serialize::InputArchive archive;
  open_archive(archive, bytes, path);
  return reading(path, [&] {
    const PolicyShape saved = read_shape(archive);
    const PolicyShape& current = algorithm.policy()->shape();
    if (saved.num_obs != current.num_obs || saved.num_actions != current.num_actions ||
        saved.critic_outputs != current.critic_outputs ||
        saved.action_limit != current.action_limit) {
      throw std::runtime_error(path.string() + ": checkpoint shape does not match the config");
    }
    algorithm.load(archive);
    return read_state(archive);
  });
}

TrainingState start_from_checkpoint(const std::string& bytes, const std::filesystem::path& path,
                                    Algorithm& algorithm) {
  torch::serialize::InputArchive archive;
  open_archive(archive, bytes, path);
  return reading(path, [&] {
    const PolicyShape shape = read_shape(archive);
    if (shape.squashed() || algorithm.policy()->shape().squashed()) {
      throw std::runtime_error(path.string() +
                               ": a SAC-family run cannot start from another run's policy (its "
                               "target critics and replay buffer do not carry over)");
    }
    ActorCritic source(shape, read_config(archive, path).policy);
    load_module_checked(archive, "policy", *source);
    try {
      copy_policy_weights(*source, *algorithm.policy());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(path.string() + ": " + e.what());
    }
    return read_state(archive);
  });
}

TrainConfig checkpoint_config(const std::filesystem::path& path) {
  torch::serialize::InputArchive archive;
  open_archive(archive, read_checkpoint_file(path), path);
  return reading(path, [&] { return read_config(archive, path); });
}

LoadedPolicy load_policy(const std::filesystem::path& path) {
  torch::serialize::InputArchive archive;
  open_archive(archive, read_checkpoint_file(path), path);
  return reading(path, [&] {
    LoadedPolicy loaded;
    loaded.config = read_config(archive, path);
    loaded.policy = ActorCritic(read_shape(archive), loaded.config.policy);
    load_module_checked(archive, "policy", *loaded.policy);
    loaded.policy->eval();
    loaded.state = read_state(archive);
    return loaded;
  });
}

}  // namespace dppo
