// The risk metrics, the value losses and the rollout targets for Python: the library's own
// functions on torch tensors (the same LibTorch as Debian's python3-torch), autograd included.
#include <torch/csrc/utils/pybind.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "dppo/algo/returns.h"
#include "dppo/algo/sr_lambda.h"
#include "dppo/algo/value_losses.h"
#include "dppo/risk/distortion.h"
#include "dppo/risk/distortion_tensor.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace dppo {
namespace {

std::string shape_of(const torch::Tensor& t) { return c10::str(t.sizes()); }

// A tensor argument of `dims` dimensions, every value real, finite and small enough that the
// squares and sums of the losses stay finite in its precision (|x| <= 1e100 in float64, 1e15 in
// float32). Torch's own errors would name no argument, or pass: a NaN in, a NaN out.
const torch::Tensor& tensor_arg(const char* name, const torch::Tensor& t, int64_t dims) {
  if (t.dim() != dims) {
    throw std::invalid_argument(std::string(name) + ": expected " + std::to_string(dims) +
                                " dimensions, got shape " + shape_of(t));
  }
  const double bound = t.scalar_type() == torch::kFloat64 ? 1e100 : 1e15;
  if (t.is_complex()) throw std::invalid_argument(std::string(name) + ": expected real values");
  if (t.numel() > 0 && !(t.to(torch::kFloat64).abs().max().item<double>() <= bound)) {
    throw std::invalid_argument(std::string(name) + ": expected finite real values within +-" +
                                (bound == 1e100 ? std::string("1e100") : std::string("1e15")));
  }
  return t;
}

void same_shape(const char* name, const torch::Tensor& t, const char* as, const torch::Tensor& u) {
  if (t.sizes() != u.sizes()) {
    throw std::invalid_argument(std::string(name) + ": expected the shape of " + as + " " +
                                shape_of(u) + ", got " + shape_of(t));
  }
}

// terminated / done / timed_out: [T, E] of 0 and 1
void mask_arg(const char* name, const torch::Tensor& t, const char* as, const torch::Tensor& like) {
  same_shape(name, t, as, like);
  const auto m = t.to(torch::kFloat64);
  if (!((m == 0) | (m == 1)).all().item<bool>()) {
    throw std::invalid_argument(std::string(name) + ": expected a mask of 0 and 1");
  }
}

double unit_arg(const char* name, double value) {
  if (!(value >= 0.0 && value <= 1.0)) {
    throw std::invalid_argument(std::string(name) + ": expected a number in [0, 1], got " +
                                std::to_string(value));
  }
  return value;
}

// pred [B, N] against target [B, M] of the value losses
void loss_args(const torch::Tensor& pred, const torch::Tensor& target) {
  tensor_arg("pred", pred, 2), tensor_arg("target", target, 2);
  if (pred.size(0) != target.size(0) || pred.size(0) < 1 || pred.size(1) < 1 ||
      target.size(1) < 1) {
    throw std::invalid_argument(
        "pred [B, N] and target [B, M]: expected the same B and B, N, M >= 1, "
        "got " +
        shape_of(pred) + " and " + shape_of(target));
  }
}

// rewards [T, E] and its masks, the rollout shape of GAE and SR(lambda)
void rollout_args(const torch::Tensor& rewards, const torch::Tensor& terminated,
                  const torch::Tensor& done, double gamma, double lambda) {
  tensor_arg("rewards", rewards, 2);
  mask_arg("terminated", terminated, "rewards", rewards);
  mask_arg("done", done, "rewards", rewards);
  unit_arg("gamma", gamma), unit_arg("lam", lambda);
}

}  // namespace

void bind_risk(py::module_& m) {
  // the config's names (risk/distortion.h): a new metric appears here with no change
  py::enum_<RiskMetric> metrics(m, "RiskMetric");
  for (const auto& [metric, name] : kRiskMetricNames.entries) {
    metrics.value(std::string(name).c_str(), metric);
  }
  m.def("parse_risk_metric", [](const std::string& name) { return parse_risk_metric(name); });
  m.def("sign_convention", &sign_convention, py::arg("metric"));
  m.def("training_range", &default_training_range, py::arg("metric"));
  m.def("valid_range", &valid_range, py::arg("metric"));
  m.def("neutral_beta", &neutral_beta, py::arg("metric"));
  m.def(
      "distort",
      [](RiskMetric metric, double beta, double tau) {
        unit_arg("tau", tau);
        distortion_weights(metric, beta, 1);  // checks beta against the metric's valid range
        return distort(metric, beta, tau);
      },
      py::arg("metric"), py::arg("beta"), py::arg("tau"));
  m.def(
      "distortion_weights",
      [](RiskMetric metric, const torch::Tensor& beta, int n) {
        return distortion_weights(metric, beta, n);
      },
      py::arg("metric"), py::arg("beta"), py::arg("n"));
  m.def(
      "distorted_value",
      [](RiskMetric metric, const torch::Tensor& quantiles, const torch::Tensor& beta) {
        return distorted_value(metric, tensor_arg("quantiles", quantiles, 2), beta);
      },
      py::arg("metric"), py::arg("quantiles"), py::arg("beta"));

  m.def(
      "energy_distance",
      [](const torch::Tensor& pred, const torch::Tensor& target) {
        loss_args(pred, target);
        return energy_distance(pred, target);
      },
      py::arg("pred"), py::arg("target"));
  m.def(
      "quantile_huber_loss",
      [](const torch::Tensor& pred, const torch::Tensor& target, double kappa) {
        loss_args(pred, target);
        if (!(kappa > 0 && std::isfinite(kappa)))
          throw std::invalid_argument("kappa: expected a finite number > 0");
        return quantile_huber_loss(pred, target, kappa);
      },
      py::arg("pred"), py::arg("target"), py::arg("kappa") = 1.0);
  m.def(
      "quantile_l1_loss",
      [](const torch::Tensor& pred, const torch::Tensor& target) {
        loss_args(pred, target);
        return quantile_l1_loss(pred, target);
      },
      py::arg("pred"), py::arg("target"));

  m.def(
      "successor",
      [](const torch::Tensor& values, const torch::Tensor& last, const torch::Tensor& at_timeout,
         const torch::Tensor& timed_out) {
        if (values.dim() != 2 && values.dim() != 3)
          throw std::invalid_argument("values: expected [T, E] or [T, E, N], got " +
                                      shape_of(values));
        tensor_arg("values", values, values.dim());
        tensor_arg("last", last, values.dim() - 1);
        if (last.sizes() != values.sizes().slice(1))
          throw std::invalid_argument("last: expected the shape of values[0], got " +
                                      shape_of(last));
        same_shape("at_timeout", tensor_arg("at_timeout", at_timeout, values.dim()), "values",
                   values);
        mask_arg("timed_out", timed_out, "values[..., 0]",
                 values.dim() == 3 ? values.select(-1, 0) : values);
        return successor(values, last, at_timeout, timed_out);
      },
      py::arg("values"), py::arg("last"), py::arg("at_timeout"), py::arg("timed_out"));
  m.def(
      "generalized_advantages",
      [](const torch::Tensor& rewards, const torch::Tensor& values,
         const torch::Tensor& next_values, const torch::Tensor& terminated,
         const torch::Tensor& done, double gamma, double lambda) {
        rollout_args(rewards, terminated, done, gamma, lambda);
        same_shape("values", tensor_arg("values", values, 2), "rewards", rewards);
        same_shape("next_values", tensor_arg("next_values", next_values, 2), "rewards", rewards);
        return generalized_advantages(rewards, values, next_values, terminated, done, gamma,
                                      lambda);
      },
      py::arg("rewards"), py::arg("values"), py::arg("next_values"), py::arg("terminated"),
      py::arg("done"), py::arg("gamma"), py::arg("lam"));
  m.def(
      "sr_lambda_targets",
      [](const torch::Tensor& rewards, const torch::Tensor& samples,
         const torch::Tensor& next_samples, const torch::Tensor& terminated,
         const torch::Tensor& done, double gamma, double lambda, uint64_t seed) {
        rollout_args(rewards, terminated, done, gamma, lambda);
        tensor_arg("samples", samples, 3), tensor_arg("next_samples", next_samples, 3);
        if (samples.sizes().slice(0, 2) != rewards.sizes() || samples.size(2) < 1)
          throw std::invalid_argument("samples: expected [T, E, M] with [T, E] of rewards " +
                                      shape_of(rewards) + ", got " + shape_of(samples));
        same_shape("next_samples", next_samples, "samples", samples);
        auto generator = at::detail::createCPUGenerator(seed);
        return sr_lambda_targets(rewards, samples, next_samples, terminated, done, gamma, lambda,
                                 generator);
      },
      py::arg("rewards"), py::arg("samples"), py::arg("next_samples"), py::arg("terminated"),
      py::arg("done"), py::arg("gamma"), py::arg("lam"), py::arg("seed") = 0);
}

}  // namespace dppo
