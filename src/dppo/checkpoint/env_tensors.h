// Zero-copy tensor views of a VecEnv's buffers; valid until the env's next step or reset.
#pragma once

#include <torch/torch.h>

#include <span>

namespace dppo {

inline torch::Tensor view_rows(std::span<const float> data, int64_t rows, int64_t width) {
  return torch::from_blob(const_cast<float*>(data.data()), {rows, width});
}

inline torch::Tensor view_column(std::span<const float> data) {
  return torch::from_blob(const_cast<float*>(data.data()), {static_cast<int64_t>(data.size())});
}

// 0/1 flags as float
inline torch::Tensor flags(std::span<const uint8_t> data) {
  return torch::from_blob(const_cast<uint8_t*>(data.data()), {static_cast<int64_t>(data.size())},
                          torch::kUInt8)
      .to(torch::kFloat);
}

}  // namespace dppo
