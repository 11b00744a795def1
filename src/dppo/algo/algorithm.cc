#include "dppo/algo/algorithm.h"

#include <limits>
#include <sstream>

namespace dppo {

namespace {

bool all_finite(const torch::Tensor& t) { return torch::isfinite(t).all().item().toBool(); }

std::string shape_text(const torch::Tensor& t) {
  std::ostringstream out;
  out << t.sizes() << " " << t.dtype();
  return out.str();
}

}  // namespace

void require_finite_parameters(const torch::nn::Module& module, const std::string& prefix) {
  for (const auto& item : module.named_parameters()) {
    if (!all_finite(item.value())) {
      throw NumericalError("parameter " + prefix + item.key() + " is not finite after the update");
    }
  }
}

void load_module_checked(torch::serialize::InputArchive& archive, const std::string& key,
                         torch::nn::Module& module) {
  std::vector<std::string> expected;
  for (const auto& item : module.named_parameters()) expected.push_back(shape_text(item.value()));
  torch::serialize::InputArchive part;
  archive.read(key, part);
  module.load(part);
  size_t i = 0;
  for (const auto& item : module.named_parameters()) {
    const std::string name = key + "." + item.key();
    const std::string& want = expected[i++];
    if (shape_text(item.value()) != want) {
      throw ContentError(name + " is " + shape_text(item.value()) + ", the config makes it " +
                         want);
    }
    if (!all_finite(item.value())) throw ContentError(name + " holds a non-finite value");
  }
}

double stat(const UpdateStats& stats, const std::string& name) {
  for (const auto& [key, value] : stats) {
    if (key == name) return value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace dppo
