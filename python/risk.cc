// The risk metrics, the value losses and the rollout targets for Python: the library's own
// functions on torch tensors (the same LibTorch as Debian's python3-torch), autograd included.
#include <torch/csrc/utils/pybind.h>

#include "dppo/algo/returns.h"
#include "dppo/algo/sr_lambda.h"
#include "dppo/algo/value_losses.h"
#include "dppo/risk/distortion.h"
#include "dppo/risk/distortion_tensor.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace dppo {

void bind_risk(py::module_& m) {
  py::enum_<RiskMetric>(m, "RiskMetric")
      .value("neutral", RiskMetric::kNeutral)
      .value("wang", RiskMetric::kWang)
      .value("cvar", RiskMetric::kCvar)
      .value("var", RiskMetric::kVar);
  m.def("parse_risk_metric", [](const std::string& name) { return parse_risk_metric(name); });
  m.def("sign_convention", &sign_convention, py::arg("metric"));
  m.def("training_range", &default_training_range, py::arg("metric"));
  m.def("valid_range", &valid_range, py::arg("metric"));
  m.def("neutral_beta", &neutral_beta, py::arg("metric"));
  m.def("distort", &distort, py::arg("metric"), py::arg("beta"), py::arg("tau"));
  m.def(
      "distortion_weights",
      [](RiskMetric metric, const torch::Tensor& beta, int n) {
        return distortion_weights(metric, beta, n);
      },
      py::arg("metric"), py::arg("beta"), py::arg("n"));
  m.def("distorted_value",
        py::overload_cast<RiskMetric, const torch::Tensor&, const torch::Tensor&>(&distorted_value),
        py::arg("metric"), py::arg("quantiles"), py::arg("beta"));

  m.def("energy_distance", &energy_distance, py::arg("pred"), py::arg("target"));
  m.def("quantile_huber_loss", &quantile_huber_loss, py::arg("pred"), py::arg("target"),
        py::arg("kappa") = 1.0);
  m.def("quantile_l1_loss", &quantile_l1_loss, py::arg("pred"), py::arg("target"));

  m.def("successor", &successor, py::arg("values"), py::arg("last"), py::arg("at_timeout"),
        py::arg("timed_out"));
  m.def("generalized_advantages", &generalized_advantages, py::arg("rewards"), py::arg("values"),
        py::arg("next_values"), py::arg("terminated"), py::arg("done"), py::arg("gamma"),
        py::arg("lam"));
  m.def(
      "sr_lambda_targets",
      [](const torch::Tensor& rewards, const torch::Tensor& samples,
         const torch::Tensor& next_samples, const torch::Tensor& terminated,
         const torch::Tensor& done, double gamma, double lambda, uint64_t seed) {
        auto generator = at::detail::createCPUGenerator(seed);
        return sr_lambda_targets(rewards, samples, next_samples, terminated, done, gamma, lambda,
                                 generator);
      },
      py::arg("rewards"), py::arg("samples"), py::arg("next_samples"), py::arg("terminated"),
      py::arg("done"), py::arg("gamma"), py::arg("lam"), py::arg("seed") = 0);
}

}  // namespace dppo
