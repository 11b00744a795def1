#include "dppo/export/exported_policy.h"

#include <torch/torch.h>

#include <stdexcept>

#include "dppo/config/method.h"
#include "dppo/config/task_registry.h"
#include "dppo/util/json.h"

namespace dppo {

namespace {

std::vector<float> values(const torch::Tensor& t) {
  const auto c = t.detach().to(torch::kFloat).contiguous();
  return {c.data_ptr<float>(), c.data_ptr<float>() + c.numel()};
}

std::vector<DenseLayer> dense_layers(const torch::nn::Sequential& net) {
  std::vector<DenseLayer> layers;
  for (const auto& module : net->children()) {
    const auto* linear = module->as<torch::nn::LinearImpl>();
    if (!linear) continue;
    layers.push_back({linear->weight.size(1), linear->weight.size(0), values(linear->weight),
                      values(linear->bias)});
  }
  return layers;
}

}  // namespace

ExportedPolicy extract_policy(const LoadedPolicy& loaded, bool with_critic) {
  const auto& policy = loaded.policy;
  const PolicyShape& shape = policy->shape();
  if (shape.beta_column < 0) throw std::runtime_error("the policy has no beta input to export");
  ExportedPolicy out;
  out.num_obs = shape.num_obs;
  out.num_actions = shape.num_actions;
  out.beta_column = shape.beta_column;
  out.activation = loaded.config.policy.activation;
  if (policy->normalizes()) {
    const auto& n = policy->normalizer;
    out.mean = values(n->mean());
    out.scale = values(1.0 / (n->var().sqrt() + n->epsilon()));
  } else {
    out.mean.assign(shape.num_obs, 0.f);
    out.scale.assign(shape.num_obs, 1.f);
  }
  out.actor = dense_layers(policy->actor->net());
  if (policy->actor->state_dependent_std()) {  // keep the mean head of the last layer
    DenseLayer& last = out.actor.back();
    last.outputs = shape.num_actions;
    last.weight.resize(last.outputs * last.inputs);
    last.bias.resize(last.outputs);
  }
  out.action_limit = shape.action_limit;
  if (with_critic && shape.squashed()) {
    throw std::runtime_error(
        "the critic of a SAC / DSAC policy is Q(s, a); only the actor exports");
  }
  if (with_critic) {
    out.critic = dense_layers(policy->critic);
    const auto columns = policy->critic_columns();
    out.critic_columns.assign(columns.data_ptr<int64_t>(),
                              columns.data_ptr<int64_t>() + columns.numel());
  }
  const RiskMetric metric = loaded.config.risk.metric;
  const BetaRange range = loaded.config.risk.range();
  out.task = loaded.config.task;
  out.algorithm = algorithm_name(loaded.config);
  out.metric = to_string(loaded.config.risk.metric);
  out.sign_convention = sign_convention(metric);
  out.beta_min = range.min;
  out.beta_max = range.max;
  out.observation_layout = "inputs: obs = the task's " + std::to_string(shape.num_obs) +
                           " raw observations without column " + std::to_string(shape.beta_column) +
                           " (beta), beta = [batch, 1]";
  out.deployment = deployment_metadata(loaded.config);
  return out;
}

std::string metadata_json(const ExportedPolicy& p) {
  const Json metadata = {{"task", p.task},
                         {"algorithm", p.algorithm},
                         {"metric", p.metric},
                         {"beta_range", {p.beta_min, p.beta_max}},
                         {"sign_convention", p.sign_convention},
                         {"observation_layout", p.observation_layout},
                         {"deployment", Json::parse(p.deployment.empty() ? "{}" : p.deployment)}};
  return metadata.dump();
}

}  // namespace dppo
