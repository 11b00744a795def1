// dppo checkpoints for Python: the seal is checked and the policy rebuilt as `dppo eval` rebuilds
// it; its tensors (actor, critic, normaliser) come out as torch tensors, its deterministic action
// and critic run here, and the export formats are written by the library's own writers.
#include <torch/csrc/utils/pybind.h>

#include "dppo/checkpoint/checkpoint.h"
#include "dppo/config/config_file.h"
#include "dppo/export/exported_policy.h"
#include "dppo/risk/distortion_tensor.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace dppo {
namespace {

class PyCheckpoint {
 public:
  explicit PyCheckpoint(const std::string& path) : loaded_(load_policy(path)) {
    loaded_.policy->eval();
  }

  const TrainConfig& config() const { return loaded_.config; }
  const TrainingState& state() const { return loaded_.state; }
  ActorCriticImpl& policy() const { return *loaded_.policy.ptr(); }

  py::dict state_dict() const {
    py::dict out;
    for (const auto& item : policy().named_parameters()) out[py::str(item.key())] = item.value();
    for (const auto& item : policy().named_buffers()) out[py::str(item.key())] = item.value();
    return out;
  }

  torch::Tensor act(const torch::Tensor& obs) const {
    check_obs(obs);
    torch::NoGradGuard no_grad;
    return policy().deterministic_action(policy().normalize(obs.to(torch::kFloat32)));
  }

  torch::Tensor critic(const torch::Tensor& obs) const {
    check_obs(obs);
    torch::NoGradGuard no_grad;
    return policy().critic_values(policy().normalize(obs.to(torch::kFloat32)));
  }

  // the risk value of the critic's quantiles at each row's own beta (its beta column)
  torch::Tensor risk_value(const torch::Tensor& obs) const {
    const auto beta = obs.select(1, policy().shape().beta_column).to(torch::kFloat64);
    return distorted_value(config().risk.metric, critic(obs), beta);
  }

  void export_to(const std::string& path, const std::string& format, bool with_critic) const {
    const auto policy = extract_policy(loaded_, with_critic);
    if (format == "torchscript") return write_torchscript(policy, path);
    if (format == "onnx") return write_onnx(policy, path);
    if (format == "runtime") return write_runtime_file(policy, path);
    throw std::invalid_argument("format: expected torchscript | onnx | runtime, got '" + format +
                                "'");
  }

 private:
  void check_obs(const torch::Tensor& obs) const {
    const int64_t n = policy().shape().num_obs;
    if (obs.dim() != 2 || obs.size(1) != n) {
      throw std::invalid_argument("obs: expected shape (batch, " + std::to_string(n) + "), got " +
                                  c10::str(obs.sizes()));
    }
    // the policy computes in float32: an observation past 1e15 would overflow its layers
    if (obs.is_complex() ||
        (obs.numel() > 0 && !(obs.to(torch::kFloat64).abs().max().item<double>() <= 1e15))) {
      throw std::invalid_argument("obs: expected finite real values within +-1e15");
    }
  }

  LoadedPolicy loaded_;
};

}  // namespace

void bind_checkpoints(py::module_& m) {
  py::class_<PyCheckpoint>(m, "Checkpoint")
      .def(py::init<const std::string&>(), py::arg("path"),
           "Loads a dppo checkpoint (its seal is checked first).")
      .def_property_readonly("task", [](const PyCheckpoint& c) { return c.config().task; })
      .def_property_readonly("algorithm",
                             [](const PyCheckpoint& c) {
                               return std::string(kAlgorithmNames.name(c.config().algorithm));
                             })
      .def_property_readonly("metric", [](const PyCheckpoint& c) { return c.config().risk.metric; })
      .def_property_readonly("beta_range",
                             [](const PyCheckpoint& c) { return c.config().risk.range(); })
      .def_property_readonly(
          "sign_convention",
          [](const PyCheckpoint& c) { return sign_convention(c.config().risk.metric); })
      .def_property_readonly("iteration", [](const PyCheckpoint& c) { return c.state().iteration; })
      .def_property_readonly("total_steps",
                             [](const PyCheckpoint& c) { return c.state().total_steps; })
      .def_property_readonly(
          "steps_per_env",
          [](const PyCheckpoint& c) {
            return c.state().total_steps / std::max(1, c.config().env.num_envs);
          },
          "Steps each of the run's envs trained for (VectorEnv.set_trained_steps takes it).")
      .def_property_readonly("num_obs",
                             [](const PyCheckpoint& c) { return c.policy().shape().num_obs; })
      .def_property_readonly("num_actions",
                             [](const PyCheckpoint& c) { return c.policy().shape().num_actions; })
      .def_property_readonly("beta_column",
                             [](const PyCheckpoint& c) { return c.policy().shape().beta_column; })
      .def_property_readonly("config_toml",
                             [](const PyCheckpoint& c) { return to_toml(c.config()); })
      .def("state_dict", &PyCheckpoint::state_dict)
      .def("act", &PyCheckpoint::act, py::arg("obs"),
           "Deterministic actions [B, num_actions] for raw observations [B, num_obs].")
      .def("critic", &PyCheckpoint::critic, py::arg("obs"),
           "The critic's outputs (quantiles, or the value) for raw observations.")
      .def("risk_value", &PyCheckpoint::risk_value, py::arg("obs"),
           "The distorted value of the critic's quantiles at each row's beta.")
      .def("export", &PyCheckpoint::export_to, py::arg("path"), py::arg("format") = "torchscript",
           py::arg("with_critic") = false);
}

}  // namespace dppo
