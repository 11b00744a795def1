// Writes the file format documented in dppo/runtime/policy_runtime.h.
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "dppo/export/exported_policy.h"
#include "dppo/runtime/policy_runtime.h"
#include "dppo/util/files.h"

namespace dppo {

namespace {

uint32_t activation_code(const std::string& name) {
  if (name == "elu") return static_cast<uint32_t>(runtime::Activation::kElu);
  if (name == "relu") return static_cast<uint32_t>(runtime::Activation::kRelu);
  if (name == "tanh") return static_cast<uint32_t>(runtime::Activation::kTanh);
  throw std::runtime_error("activation '" + name + "' has no runtime code");
}

struct Writer {
  std::vector<uint8_t> bytes;
  void raw(const void* data, size_t size) {
    const auto* p = static_cast<const uint8_t*>(data);
    bytes.insert(bytes.end(), p, p + size);
  }
  void u32(uint64_t v) {
    const uint32_t x = static_cast<uint32_t>(v);
    raw(&x, 4);
  }
  void floats(const std::vector<float>& v) { raw(v.data(), 4 * v.size()); }
};

}  // namespace

void write_runtime_file(const ExportedPolicy& policy, const std::string& path) {
  Writer w;
  w.raw(runtime::kMagic, sizeof runtime::kMagic);
  w.u32(runtime::kVersion);
  w.u32(policy.num_obs);
  w.u32(policy.num_actions);
  w.u32(policy.beta_column);
  w.u32(activation_code(policy.activation));
  const float limit = static_cast<float>(policy.action_limit);
  w.raw(&limit, 4);
  const float range[2] = {static_cast<float>(policy.beta_min), static_cast<float>(policy.beta_max)};
  w.raw(range, sizeof range);
  const std::string metadata = metadata_json(policy);
  w.u32(metadata.size());
  w.raw(metadata.data(), metadata.size());
  w.u32(policy.actor.size());
  w.u32(policy.actor.front().inputs);
  for (const auto& layer : policy.actor) w.u32(layer.outputs);
  w.floats(policy.mean);
  w.floats(policy.scale);
  for (const auto& layer : policy.actor) {
    w.floats(layer.weight);
    w.floats(layer.bias);
  }
  w.u32(runtime::fnv1a(w.bytes.data(), w.bytes.size()));
  write_file_atomically(path, std::string(w.bytes.begin(), w.bytes.end()));
}

}  // namespace dppo
