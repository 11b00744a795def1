// Sorting short rows of floats (a critic's 100-200 quantiles, many thousands of rows per update)
// by LSD radix on their bits: four byte passes, no data-dependent branches. std::sort spends most
// of its time on mispredicted comparisons there (about 9 us for 200 random floats on this
// project's machine; bench BM_SortRows). Stable, so equal values keep their index order; NaNs go
// to the ends by sign.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace dppo {

// The order of uint32 keys is the order of the floats they come from.
inline uint32_t float_sort_key(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return (bits & 0x80000000u) ? ~bits : bits | 0x80000000u;
}

inline float float_from_sort_key(uint32_t key) {
  const uint32_t bits = (key & 0x80000000u) ? key & 0x7fffffffu : ~key;
  float x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// Reusable buffers for sorting one row after another (one per thread).
class RowSorter {
 public:
  // Sorts x[0..n) ascending into `values`, and into `index` the position in x of each.
  void sort(const float* x, int n, float* values, int32_t* index) {
    if (n <= 0) return;
    keys_.resize(n), scratch_keys_.resize(n), items_.resize(n), scratch_items_.resize(n);
    uint32_t count[4][256] = {};
    for (int i = 0; i < n; ++i) {
      const uint32_t k = float_sort_key(x[i]);
      keys_[i] = k, items_[i] = i;
      for (int pass = 0; pass < 4; ++pass) ++count[pass][(k >> (8 * pass)) & 0xff];
    }
    uint32_t* keys = keys_.data();
    uint32_t* other_keys = scratch_keys_.data();
    int32_t* items = items_.data();
    int32_t* other_items = scratch_items_.data();
    for (int pass = 0; pass < 4; ++pass) {
      const int shift = 8 * pass;
      if (count[pass][(keys[0] >> shift) & 0xff] == static_cast<uint32_t>(n)) continue;  // one byte
      uint32_t offset[256];
      uint32_t total = 0;
      for (int b = 0; b < 256; ++b) offset[b] = total, total += count[pass][b];
      for (int i = 0; i < n; ++i) {
        const uint32_t slot = offset[(keys[i] >> shift) & 0xff]++;
        other_keys[slot] = keys[i], other_items[slot] = items[i];
      }
      std::swap(keys, other_keys);
      std::swap(items, other_items);
    }
    for (int i = 0; i < n; ++i) values[i] = float_from_sort_key(keys[i]);
    if (index) std::memcpy(index, items, sizeof(int32_t) * n);
  }

  // double rows (tests, float64 runs) by std::sort: training's rows are float
  void sort(const double* x, int n, double* values, int32_t* index) {
    if (n <= 0) return;
    items_.resize(n);
    for (int i = 0; i < n; ++i) items_[i] = i;
    std::stable_sort(items_.begin(), items_.end(),
                     [x](int32_t a, int32_t b) { return x[a] < x[b]; });
    std::vector<double> sorted(n);
    for (int i = 0; i < n; ++i) sorted[i] = x[items_[i]];
    std::copy(sorted.begin(), sorted.end(), values);
    if (index) std::copy(items_.begin(), items_.end(), index);
  }

 private:
  std::vector<uint32_t> keys_, scratch_keys_;
  std::vector<int32_t> items_, scratch_items_;
};

}  // namespace dppo
