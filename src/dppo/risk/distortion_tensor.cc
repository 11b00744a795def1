#include "dppo/risk/distortion_tensor.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dppo/util/parallel.h"
#include "dppo/util/radix_sort.h"

namespace dppo {

namespace {

// w_eta^-1(u) elementwise (distortion.cc's bisection, on every row at once); u [1, n + 1], eta
// [B, 1] -> [B, n + 1], exactly 0 and 1 at u = 0 and 1
torch::Tensor inverse_tversky_kahneman(const torch::Tensor& u, const torch::Tensor& eta) {
  const auto target = u.expand({eta.size(0), u.size(1)});
  auto low = torch::zeros_like(target), high = torch::ones_like(target);
  for (int i = 0; i < 64; ++i) {
    const auto mid = 0.5 * (low + high);
    const auto a = mid.pow(eta);
    const auto below = a / (a + (1.0 - mid).pow(eta)).pow(1.0 / eta) < target;
    low = torch::where(below, mid, low);
    high = torch::where(below, high, mid);
  }
  const auto inside = 0.5 * (low + high);
  return torch::where(target <= 0.0, target, torch::where(target >= 1.0, target, inside));
}

// g_beta(tau) elementwise; tau [1, n + 1], beta [B, 1] -> [B, n + 1]
torch::Tensor distort_fractions(RiskMetric metric, const torch::Tensor& tau,
                                const torch::Tensor& beta) {
  switch (metric) {
    case RiskMetric::kNeutral:
      return tau.expand({beta.size(0), tau.size(1)});
    case RiskMetric::kWang: {
      // Phi(Phi^-1(tau) + beta); tau = 0 and 1 give -inf and +inf, whose CDF is exactly 0 and 1
      const auto z = std::sqrt(2.0) * torch::erfinv(2.0 * tau - 1.0) + beta;
      return 0.5 * torch::erfc(-z / std::sqrt(2.0));
    }
    case RiskMetric::kCvar:
      return torch::clamp_max(tau / beta, 1.0);
    case RiskMetric::kVar:
      return (tau >= beta).to(torch::kFloat64);
    case RiskMetric::kCpw:
      return inverse_tversky_kahneman(tau, beta);
    case RiskMetric::kPow:
      return torch::where(beta >= 0, tau.pow(1.0 + beta), 1.0 - (1.0 - tau).pow(1.0 - beta));
  }
  return tau;
}

// beta: a scalar or one value per row, finite and in the metric's valid range
void check_betas(RiskMetric metric, const torch::Tensor& beta) {
  if (beta.dim() > 1) {
    throw std::invalid_argument("beta: expected a scalar or a 1-D tensor, got " +
                                std::to_string(beta.dim()) + " dimensions");
  }
  if (beta.numel() == 0 || metric == RiskMetric::kNeutral) return;
  const auto b = beta.to(torch::kFloat64);
  const BetaRange valid = valid_range(metric);
  const double low = b.min().item<double>(), high = b.max().item<double>();
  if (!torch::isfinite(b).all().item<bool>() || low < valid.min || high > valid.max) {
    std::ostringstream m;
    m << "beta: expected finite values in [" << valid.min << ", " << valid.max << "] ("
      << sign_convention(metric) << "), got values in [" << low << ", " << high << "]";
    throw std::invalid_argument(m.str());
  }
}

}  // namespace

torch::Tensor distortion_weights(RiskMetric metric, const torch::Tensor& beta, int n) {
  if (n < 1 || n > kMaxQuantiles) {
    throw std::invalid_argument("n: expected 1 to " + std::to_string(kMaxQuantiles) +
                                " quantiles, got " + std::to_string(n));
  }
  check_betas(metric, beta);
  const auto b = beta.to(torch::kFloat64).reshape({-1, 1});
  const auto tau = torch::arange(n + 1, torch::kFloat64).div_(n).unsqueeze(0);
  const auto g = distort_fractions(metric, tau, b);
  return g.slice(1, 1) - g.slice(1, 0, n);
}

namespace {

// sum_k weights[which[b], k] * (row b of quantiles, ascending), without autograd: each row sorted
// in a small buffer by radix (no [B, N] sorted copy and int64 index tensor as torch::sort makes).
torch::Tensor sorted_weighted_sum(const torch::Tensor& quantiles, const torch::Tensor& weights,
                                  const torch::Tensor& which) {
  const auto q = quantiles.contiguous();
  const auto w = weights.to(torch::kFloat64).contiguous();
  const auto index = which.to(torch::kLong).contiguous();
  const int64_t rows = q.size(0), n = q.size(1);
  auto out = torch::empty({rows}, q.options());
  AT_DISPATCH_FLOATING_TYPES(q.scalar_type(), "distorted_value", [&] {
    const scalar_t* qp = q.data_ptr<scalar_t>();
    const double* wp = w.data_ptr<double>();
    const int64_t* ip = index.data_ptr<int64_t>();
    scalar_t* op = out.data_ptr<scalar_t>();
    parallel_for(0, rows, 256, [&](int64_t begin, int64_t end) {
      RowSorter sorter;
      std::vector<scalar_t> row(n);
      for (int64_t b = begin; b < end; ++b) {
        sorter.sort(qp + b * n, static_cast<int>(n), row.data(), nullptr);
        const double* weight = wp + ip[b] * n;
        double value = 0;
        for (int64_t k = 0; k < n; ++k) value += weight[k] * row[k];
        op[b] = static_cast<scalar_t>(value);
      }
    });
  });
  return out;
}

}  // namespace

torch::Tensor distorted_value(RiskMetric metric, const torch::Tensor& quantiles,
                              const torch::Tensor& beta) {
  if (quantiles.dim() != 2 || quantiles.size(1) < 1) {
    throw std::invalid_argument("quantiles: expected a 2-D tensor [B, N], N >= 1");
  }
  if (beta.numel() != quantiles.size(0) || beta.dim() > 1) {
    throw std::invalid_argument("beta: expected one value per row of quantiles (" +
                                std::to_string(quantiles.size(0)) + " in 1 dimension), got " +
                                std::to_string(beta.numel()) + " in " + std::to_string(beta.dim()));
  }
  if (metric == RiskMetric::kNeutral) return quantiles.mean(1);
  const int64_t n = quantiles.size(1);
  // an env keeps its beta over a rollout: the weights of each distinct beta are computed once
  const auto [distinct, which] = torch::_unique(beta.reshape({-1}), /*sorted=*/false,
                                                /*return_inverse=*/true);
  const auto weights = distortion_weights(metric, distinct, static_cast<int>(n));
  if (!(quantiles.requires_grad() && torch::GradMode::is_enabled())) {
    return sorted_weighted_sum(quantiles, weights, which);
  }
  const auto sorted = std::get<0>(quantiles.sort(1));
  return (weights.to(quantiles.scalar_type()).index_select(0, which) * sorted).sum(1);
}

}  // namespace dppo
