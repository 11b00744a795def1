#include "dppo/algo/value_losses.h"

#include <torch/torch.h>

#include <algorithm>

#include "dppo/util/parallel.h"
#include "dppo/util/radix_sort.h"

namespace dppo {

namespace {

// Sorted targets of each row and their prefix sums of y and y^2, with a leading zero column, so
// that sums over "targets below a threshold" are gathers at searchsorted positions.
struct SortedTargets {
  torch::Tensor y;     // [B, M] ascending
  torch::Tensor sum1;  // [B, M + 1]
  torch::Tensor sum2;  // [B, M + 1]
  int64_t count;

  // number of targets below (or, with right = true, not above) each threshold [B, K]
  torch::Tensor rank(const torch::Tensor& threshold, bool right = false) const {
    return torch::searchsorted(y, threshold.contiguous(), /*out_int32=*/false, right);
  }
};

SortedTargets sort_targets(const torch::Tensor& target) {
  const auto y = sorted_rows(target);
  const auto zero = torch::zeros({y.size(0), 1}, y.options());
  return {y, torch::cat({zero, y.cumsum(1)}, 1), torch::cat({zero, (y * y).cumsum(1)}, 1),
          y.size(1)};
}

// Centre both sets on the target mean (every loss here is shift invariant), so that prefix sums
// of large returns do not cancel; `dtype` is float64 where squares are summed.
std::pair<torch::Tensor, torch::Tensor> centred(const torch::Tensor& pred,
                                                const torch::Tensor& target,
                                                torch::ScalarType dtype) {
  TORCH_CHECK(pred.dim() == 2 && target.dim() == 2 && pred.size(0) == target.size(0),
              "value loss: expected pred [B, N] and target [B, M] with the same B, got ",
              pred.sizes(), " and ", target.sizes());
  const auto y = target.detach().to(dtype);
  const auto shift = y.mean(1, true);
  return {pred.to(dtype) - shift, y - shift};
}

torch::Tensor quantile_fractions(int64_t n, const torch::TensorOptions& options) {
  return (torch::arange(n, options) * 2 + 1) / (2.0 * n);
}

}  // namespace

torch::Tensor quantile_huber_loss(const torch::Tensor& pred, const torch::Tensor& target,
                                  double kappa) {
  TORCH_CHECK(kappa > 0, "quantile_huber_loss: kappa must be positive");
  const auto [theta, y] = centred(pred, target, torch::kFloat64);
  const auto t = sort_targets(y);
  // region boundaries among the sorted targets: y < theta - kappa | < theta | <= theta + kappa |
  // above
  const auto k_far_below = t.rank(theta - kappa);
  const auto k_below = t.rank(theta);
  const auto k_near_above = t.rank(theta + kappa, /*right=*/true);
  const auto s1 = [&](const torch::Tensor& k) { return t.sum1.gather(1, k); };
  const auto s2 = [&](const torch::Tensor& k) { return t.sum2.gather(1, k); };
  const auto m = torch::full_like(k_below, t.count);
  // linear parts: kappa (|d| - kappa / 2) summed over a region
  const auto n_far_below = k_far_below.to(theta.scalar_type());
  const auto n_far_above = (m - k_near_above).to(theta.scalar_type());
  const auto far_below = kappa * (n_far_below * (theta - kappa / 2) - s1(k_far_below));
  const auto far_above = kappa * (s1(m) - s1(k_near_above) - n_far_above * (theta + kappa / 2));
  // quadratic parts: sum (y - theta)^2 / 2 = (S2 - 2 theta S1 + n theta^2) / 2
  const auto quadratic = [&](const torch::Tensor& lo, const torch::Tensor& hi) {
    const auto n = (hi - lo).to(theta.scalar_type());
    return 0.5 * (s2(hi) - s2(lo) - 2 * theta * (s1(hi) - s1(lo)) + n * theta * theta);
  };
  const auto near_below = quadratic(k_far_below, k_below);
  const auto near_above = quadratic(k_below, k_near_above);
  const auto tau = quantile_fractions(theta.size(1), theta.options());
  const auto per_quantile = (1 - tau) * (far_below + near_below) + tau * (near_above + far_above);
  return (per_quantile.mean() / t.count).to(pred.scalar_type());
}

torch::Tensor quantile_l1_loss(const torch::Tensor& pred, const torch::Tensor& target) {
  const auto [theta, y] = centred(pred, target, pred.scalar_type());
  const auto t = sort_targets(y);
  // (1 - tau) sum_{y < theta} (theta - y) + tau sum_{y >= theta} (y - theta)
  const auto k = t.rank(theta);
  const auto n_below = k.to(theta.scalar_type());
  const auto sum_below = t.sum1.gather(1, k);
  const auto below = n_below * theta - sum_below;
  const auto above = (t.sum1.slice(1, t.count) - sum_below) - (t.count - n_below) * theta;
  const auto tau = quantile_fractions(theta.size(1), theta.options());
  return (((1 - tau) * below + tau * above).mean() / t.count).to(pred.scalar_type());
}

torch::Tensor sorted_rows(const torch::Tensor& x) {
  TORCH_CHECK(x.dim() >= 1, "sorted_rows: expected at least one dimension");
  const auto in = x.detach().contiguous();
  auto out = torch::empty_like(in);
  const int64_t n = in.size(-1), rows = n > 0 ? in.numel() / n : 0;
  AT_DISPATCH_FLOATING_TYPES(in.scalar_type(), "sorted_rows", [&] {
    const scalar_t* ip = in.data_ptr<scalar_t>();
    scalar_t* op = out.data_ptr<scalar_t>();
    parallel_for(0, rows, 256, [&](int64_t begin, int64_t end) {
      RowSorter sorter;
      for (int64_t b = begin; b < end; ++b) {
        const scalar_t* row = ip + b * n;
        if (std::is_sorted(row, row + n)) {
          std::copy(row, row + n, op + b * n);
        } else {
          sorter.sort(row, static_cast<int>(n), op + b * n, nullptr);
        }
      }
    });
  });
  return out;
}

torch::Tensor resample(const torch::Tensor& samples, int64_t count, torch::Generator& generator) {
  const auto index = torch::randint(samples.size(1), {samples.size(0), count}, generator,
                                    torch::TensorOptions().dtype(torch::kLong));
  return samples.gather(1, index);
}

}  // namespace dppo
