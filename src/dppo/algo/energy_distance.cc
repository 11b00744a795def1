// The energy distance as one fused kernel per row: both sets sorted once (by radix), the cross
// term by a merge, the self terms from ranks, and the exact gradient with respect to the
// predictions computed in the same pass (no autograd graph through sorts and gathers: ~6x faster
// at N = M = 100 than the tensor-op version it replaced).
#include <torch/torch.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "dppo/algo/value_losses.h"
#include "dppo/util/parallel.h"
#include "dppo/util/radix_sort.h"

namespace dppo {

namespace {

// Energy distance of one row and d loss / d x_i, for x [n] predictions and y [m] targets:
//   2 E|X - Y| - E|X - X'| - E|Y - Y'| over the empirical distributions (V-statistics).
// With x ascending, k_i = #{y < x_i}: sum_j |x_i - y_j| = x_i (2 k_i - m) - 2 S(k_i) + S(m), and
//   d/dx_i = 2 (2 k_i - m) / (n m) - 2 (2 r_i - n + 1) / n^2, r_i the 0-based rank of x_i.
template <typename T>
struct RowBuffers {
  RowSorter sorter;
  std::vector<T> xs, ys;
  std::vector<int32_t> position;  // of each sorted x in its row
};

// `row` ascending: itself when it already is (PPO sorts its targets once per update; a critic's
// quantiles may come out in order), else sorted into `sorted` with each value's position in
// `position` when given.
template <typename T>
const T* ascending(const T* row, int64_t size, std::vector<T>& sorted, RowSorter& sorter,
                   std::vector<int32_t>* position) {
  if (std::is_sorted(row, row + size)) {
    if (position) position->clear();
    return row;
  }
  sorted.resize(size);
  if (position) position->resize(size);
  sorter.sort(row, static_cast<int>(size), sorted.data(), position ? position->data() : nullptr);
  return sorted.data();
}

template <typename T>
double energy_row(const T* x, const T* y, int64_t n, int64_t m, T* grad, double grad_scale,
                  RowBuffers<T>& buffers) {
  auto& [sorter, x_buffer, y_buffer, position] = buffers;
  const T* ys = ascending(y, m, y_buffer, sorter, nullptr);
  const T* xs = ascending(x, n, x_buffer, sorter, &position);
  const int32_t* where = position.empty() ? nullptr : position.data();
  const double total_y = std::accumulate(ys, ys + m, 0.0);
  const double cross_grad = 2.0 * grad_scale / (n * m), self_grad = 2.0 * grad_scale / (n * n);
  double cross = 0, self_x = 0, self_y = 0, below = 0;
  int64_t k = 0;
  for (int64_t r = 0; r < n; ++r) {
    const double xi = xs[r];
    while (k < m && ys[k] < xi) below += ys[k++];
    cross += xi * (2.0 * k - m) - 2.0 * below + total_y;
    self_x += (2.0 * r - n + 1) * xi;
    const double g = cross_grad * (2.0 * k - m) - self_grad * (2.0 * r - n + 1);
    grad[where ? where[r] : r] = static_cast<T>(g);
  }
  for (int64_t j = 0; j < m; ++j) self_y += (2.0 * j - m + 1) * ys[j];
  return 2.0 * cross / (n * m) - 2.0 * self_x / (n * n) - 2.0 * self_y / (m * m);
}

class EnergyDistance : public torch::autograd::Function<EnergyDistance> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& pred,
                               const torch::Tensor& target) {
    const auto x = pred.detach().contiguous();
    const auto y = target.detach().to(pred.scalar_type()).contiguous();
    const int64_t rows = x.size(0), n = x.size(1), m = y.size(1);
    auto grad = torch::empty_like(x);
    std::vector<double> per_row(rows);
    AT_DISPATCH_FLOATING_TYPES(x.scalar_type(), "energy_distance", [&] {
      const scalar_t* xp = x.data_ptr<scalar_t>();
      const scalar_t* yp = y.data_ptr<scalar_t>();
      scalar_t* gp = grad.data_ptr<scalar_t>();
      parallel_for(0, rows, 64, [&](int64_t begin, int64_t end) {
        RowBuffers<scalar_t> buffers;
        for (int64_t b = begin; b < end; ++b) {
          per_row[b] = energy_row(xp + b * n, yp + b * m, n, m, gp + b * n, 1.0 / rows, buffers);
        }
      });
    });
    ctx->save_for_backward({grad});
    const double mean = std::accumulate(per_row.begin(), per_row.end(), 0.0) / rows;
    return torch::tensor(mean, pred.options().requires_grad(false));
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad_output) {
    const auto grad = ctx->get_saved_variables()[0];
    return {grad * grad_output[0], torch::Tensor()};
  }
};

}  // namespace

torch::Tensor energy_distance(const torch::Tensor& pred, const torch::Tensor& target) {
  TORCH_CHECK(pred.dim() == 2 && target.dim() == 2 && pred.size(0) == target.size(0),
              "value loss: expected pred [B, N] and target [B, M] with the same B, got ",
              pred.sizes(), " and ", target.sizes());
  TORCH_CHECK(pred.size(0) > 0 && pred.size(1) > 0 && target.size(1) > 0,
              "energy_distance: empty sample sets");
  return EnergyDistance::apply(pred, target);
}

}  // namespace dppo
