// A TorchScript module built in C++: forward(obs, beta) -> action, and with the critic
// quantiles(obs, beta) -> [batch, N]. Loads with torch.jit.load (Python) and torch::jit::load.
#include <torch/script.h>
#include <torch/torch.h>

#include <sstream>

#include "dppo/export/exported_policy.h"
#include "dppo/util/files.h"

namespace dppo {

namespace {

torch::Tensor tensor(const std::vector<float>& v, std::vector<int64_t> shape) {
  return torch::tensor(v).reshape(shape);
}

// Registers a network's layers as <prefix>_w<i>, <prefix>_b<i> and returns the script lines that
// apply them to `x`.
std::string mlp_script(torch::jit::Module& module, const std::vector<DenseLayer>& layers,
                       const std::string& prefix, const std::string& activation) {
  std::ostringstream s;
  for (size_t i = 0; i < layers.size(); ++i) {
    const auto& l = layers[i];
    const std::string w = prefix + "_w" + std::to_string(i), b = prefix + "_b" + std::to_string(i);
    module.register_parameter(w, tensor(l.weight, {l.outputs, l.inputs}), false);
    module.register_parameter(b, tensor(l.bias, {l.outputs}), false);
    const std::string linear = "torch.addmm(self." + b + ", x, self." + w + ".t())";
    s << "    x = " << (i + 1 < layers.size() ? "torch." + activation + "(" + linear + ")" : linear)
      << "\n";
  }
  return s.str();
}

}  // namespace

void write_torchscript(const ExportedPolicy& p, const std::string& path) {
  torch::jit::Module module("DppoPolicy");
  module.register_parameter("mean", tensor(p.mean, {p.num_obs}), false);
  module.register_parameter("scale", tensor(p.scale, {p.num_obs}), false);
  module.register_attribute("metadata", c10::StringType::get(), metadata_json(p));
  const std::string c = std::to_string(p.beta_column);
  const std::string normalised = "    x = torch.cat([obs[:, :" + c + "], beta, obs[:, " + c +
                                 ":]], 1)\n" + "    x = (x - self.mean) * self.scale\n";
  std::string script = "def forward(self, obs: Tensor, beta: Tensor) -> Tensor:\n" + normalised +
                       mlp_script(module, p.actor, "actor", p.activation);
  if (p.action_limit > 0) {
    module.register_parameter("action_limit", torch::tensor(static_cast<float>(p.action_limit)),
                              false);
    script += "    x = torch.tanh(x) * self.action_limit\n";
  }
  script += "    return x\n";
  if (!p.critic.empty()) {
    module.register_buffer("critic_columns", torch::tensor(p.critic_columns, torch::kLong));
    script += "def quantiles(self, obs: Tensor, beta: Tensor) -> Tensor:\n" + normalised +
              "    x = torch.index_select(x, 1, self.critic_columns)\n" +
              mlp_script(module, p.critic, "critic", p.activation) + "    return x\n";
  }
  module.define(script);
  std::ostringstream bytes;
  module.save(bytes);
  write_file_atomically(path, bytes.str());
}

}  // namespace dppo
