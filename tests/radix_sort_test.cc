// The radix row sorter behind the value losses and the distortion: the same order as a stable
// comparison sort, special values included, and sorted_rows against torch::sort.
#include "dppo/util/radix_sort.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <type_traits>

#include "dppo/algo/value_losses.h"

namespace dppo {
namespace {

template <typename T>
void expect_stable_sorted(const std::vector<T>& x) {
  const int n = static_cast<int>(x.size());
  std::vector<T> values(n);
  std::vector<int32_t> index(n);
  RowSorter sorter;
  sorter.sort(x.data(), n, values.data(), index.data());
  std::vector<int32_t> expected(n);
  std::iota(expected.begin(), expected.end(), 0);
  // equal values by position; the float radix orders bit patterns, so -0 comes before +0 there
  constexpr bool kBits = std::is_same_v<T, float>;
  const auto key = [&](int32_t i) { return std::pair{x[i], kBits && std::signbit(x[i]) ? 0 : 1}; };
  std::stable_sort(expected.begin(), expected.end(),
                   [&](int32_t a, int32_t b) { return key(a) < key(b); });
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(index[i], expected[i]) << "n = " << n << ", position " << i;
    ASSERT_EQ(std::memcmp(&values[i], &x[index[i]], sizeof(T)), 0);
  }
}

TEST(RadixSort, OrdersLikeAStableSortWithSpecialValues) {
  const float inf = std::numeric_limits<float>::infinity();
  const float tiny = std::numeric_limits<float>::denorm_min();
  std::vector<float> special = {3.5f,   -0.0f, 0.0f,   -inf, inf,   tiny, -tiny,  1e30f,
                                -1e30f, 3.5f,  -2.25f, 0.0f, -0.0f, 7.0f, -2.25f, 1.0f};
  expect_stable_sorted(special);
  std::mt19937 rng(3);
  std::normal_distribution<float> normal(0.0f, 10.0f);
  for (int n : {1, 2, 7, 100, 200, 1000}) {
    std::vector<float> x(n);
    for (auto& v : x) v = std::round(normal(rng) * 4) / 4;  // many ties
    expect_stable_sorted(x);
    std::vector<double> d(x.begin(), x.end());
    expect_stable_sorted(d);
  }
  // one shared exponent byte (every value in [1, 2)): the passes it skips still sort
  std::vector<float> narrow(50);
  for (int i = 0; i < 50; ++i) narrow[i] = 1.0f + static_cast<float>((i * 37) % 50) / 64;
  expect_stable_sorted(narrow);
}

TEST(RadixSort, KeysRoundTripAndKeepTheOrder) {
  for (float x : {-3.0f, -0.0f, 0.0f, 1e-40f, 2.5f, std::numeric_limits<float>::max()}) {
    const float back = float_from_sort_key(float_sort_key(x));
    EXPECT_EQ(std::memcmp(&back, &x, sizeof x), 0) << x;
  }
  EXPECT_LT(float_sort_key(-1.0f), float_sort_key(-0.5f));
  EXPECT_LT(float_sort_key(-0.5f), float_sort_key(0.25f));
}

TEST(SortedRows, MatchesTorchSortOverTheLastDimension) {
  for (auto dtype : {torch::kFloat32, torch::kFloat64}) {
    const auto x = torch::randn({3, 5, 64}, dtype);
    EXPECT_TRUE(torch::equal(sorted_rows(x), std::get<0>(x.sort(-1)))) << dtype;
    const auto sorted = std::get<0>(x.sort(-1));
    EXPECT_TRUE(torch::equal(sorted_rows(sorted), sorted));
  }
  EXPECT_EQ(sorted_rows(torch::empty({4, 0})).sizes(), torch::IntArrayRef({4, 0}));
}

}  // namespace
}  // namespace dppo
