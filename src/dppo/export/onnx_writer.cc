// An ONNX model (opset 13) of the exported policy: inputs obs [batch, num_obs - 1] and
// beta [batch, 1], output action [batch, num_actions] (and quantiles [batch, N] with the critic),
// with the observation layout, metric, beta range and sign convention as metadata. Checked with
// the ONNX checker before it is written.
#include <onnx/checker.h>
#include <onnx/onnx_pb.h>

#include <fstream>
#include <limits>
#include <stdexcept>

#include "dppo/export/exported_policy.h"
#include "dppo/util/files.h"

namespace dppo {

namespace {

class GraphBuilder {
 public:
  explicit GraphBuilder(onnx::GraphProto* graph) : graph_(graph) {}

  std::string floats(const std::string& name, const std::vector<float>& v,
                     const std::vector<int64_t>& dims) {
    auto* t = graph_->add_initializer();
    t->set_name(name);
    t->set_data_type(onnx::TensorProto::FLOAT);
    for (int64_t d : dims) t->add_dims(d);
    t->mutable_float_data()->Assign(v.begin(), v.end());
    return name;
  }

  std::string ints(const std::string& name, const std::vector<int64_t>& v) {
    auto* t = graph_->add_initializer();
    t->set_name(name);
    t->set_data_type(onnx::TensorProto::INT64);
    t->add_dims(static_cast<int64_t>(v.size()));
    t->mutable_int64_data()->Assign(v.begin(), v.end());
    return name;
  }

  onnx::NodeProto* node(const std::string& op, const std::vector<std::string>& inputs,
                        const std::string& output) {
    auto* n = graph_->add_node();
    n->set_op_type(op);
    n->set_name(output + "_" + op);
    for (const auto& i : inputs) n->add_input(i);
    n->add_output(output);
    return n;
  }

  void io(bool input, const std::string& name, int64_t width) {
    auto* v = input ? graph_->add_input() : graph_->add_output();
    v->set_name(name);
    auto* type = v->mutable_type()->mutable_tensor_type();
    type->set_elem_type(onnx::TensorProto::FLOAT);
    type->mutable_shape()->add_dim()->set_dim_param("batch");
    type->mutable_shape()->add_dim()->set_dim_value(width);
  }

  // Gemm layers with the activation between them; returns the output name.
  std::string mlp(std::string x, const std::vector<DenseLayer>& layers, const std::string& prefix,
                  const std::string& activation, const std::string& output) {
    for (size_t i = 0; i < layers.size(); ++i) {
      const auto& l = layers[i];
      const std::string id = prefix + std::to_string(i);
      const bool last = i + 1 == layers.size();
      const std::string y = last ? output : id + "_linear";
      auto* gemm = node("Gemm",
                        {x, floats(id + "_weight", l.weight, {l.outputs, l.inputs}),
                         floats(id + "_bias", l.bias, {l.outputs})},
                        y);
      auto* trans_b = gemm->add_attribute();
      trans_b->set_name("transB");
      trans_b->set_type(onnx::AttributeProto::INT);
      trans_b->set_i(1);
      x = y;
      if (!last) x = activate(x, activation, id + "_act");
    }
    return x;
  }

 private:
  std::string activate(const std::string& x, const std::string& activation, const std::string& y) {
    if (activation == "elu") {
      auto* n = node("Elu", {x}, y);
      auto* alpha = n->add_attribute();
      alpha->set_name("alpha");
      alpha->set_type(onnx::AttributeProto::FLOAT);
      alpha->set_f(1.0f);
    } else if (activation == "relu") {
      node("Relu", {x}, y);
    } else {
      node("Tanh", {x}, y);
    }
    return y;
  }

  onnx::GraphProto* graph_;
};

void add_metadata(onnx::ModelProto& model, const std::string& key, const std::string& value) {
  auto* entry = model.add_metadata_props();
  entry->set_key(key);
  entry->set_value(value);
}

// The model's identity and the policy's metadata.
void describe(onnx::ModelProto& model, const ExportedPolicy& p) {
  model.set_ir_version(onnx::IR_VERSION);
  model.set_producer_name("dppo");
  model.set_doc_string("dppo risk-aware policy: action = actor mean of (obs with beta inserted)");
  auto* opset = model.add_opset_import();
  opset->set_domain("");
  opset->set_version(13);
  add_metadata(model, "task", p.task);
  add_metadata(model, "algorithm", p.algorithm);
  add_metadata(model, "risk_metric", p.metric);
  add_metadata(model, "beta_range", std::to_string(p.beta_min) + "," + std::to_string(p.beta_max));
  add_metadata(model, "sign_convention", p.sign_convention);
  add_metadata(model, "observation_layout", p.observation_layout);
  add_metadata(model, "beta_column", std::to_string(p.beta_column));
  add_metadata(model, "deployment", p.deployment);
}

// full observation "full_obs": obs[:, :c], beta, obs[:, c:] (empty parts left out)
void insert_beta(GraphBuilder& g, const ExportedPolicy& p) {
  std::vector<std::string> parts;
  const int64_t c = p.beta_column;
  const auto axes = g.ints("axis_1", {1});
  if (c > 0) {
    g.node("Slice", {"obs", g.ints("head_start", {0}), g.ints("head_end", {c}), axes}, "obs_head");
    parts.push_back("obs_head");
  }
  parts.push_back("beta");
  if (c < p.num_obs - 1) {
    g.node("Slice",
           {"obs", g.ints("tail_start", {c}),
            g.ints("tail_end", {std::numeric_limits<int64_t>::max()}), axes},
           "obs_tail");
    parts.push_back("obs_tail");
  }
  auto* concat = g.node("Concat", parts, "full_obs");
  auto* axis = concat->add_attribute();
  axis->set_name("axis");
  axis->set_type(onnx::AttributeProto::INT);
  axis->set_i(1);
}

}  // namespace

void write_onnx(const ExportedPolicy& p, const std::string& path) {
  onnx::ModelProto model;
  describe(model, p);
  auto* graph = model.mutable_graph();
  graph->set_name("dppo_policy");
  GraphBuilder g(graph);
  g.io(true, "obs", p.num_obs - 1);
  g.io(true, "beta", 1);
  g.io(false, "action", p.num_actions);

  insert_beta(g, p);
  g.node("Sub", {"full_obs", g.floats("obs_mean", p.mean, {p.num_obs})}, "centred_obs");
  g.node("Mul", {"centred_obs", g.floats("obs_scale", p.scale, {p.num_obs})}, "normalised_obs");
  if (p.action_limit > 0) {  // SAC: action_limit * tanh(actor output)
    g.mlp("normalised_obs", p.actor, "actor", p.activation, "actor_output");
    g.node("Tanh", {"actor_output"}, "squashed_action");
    g.node("Mul",
           {"squashed_action", g.floats("action_limit", {static_cast<float>(p.action_limit)}, {1})},
           "action");
  } else {
    g.mlp("normalised_obs", p.actor, "actor", p.activation, "action");
  }

  if (!p.critic.empty()) {
    g.io(false, "quantiles", p.critic.back().outputs);
    auto* gather = g.node("Gather", {"normalised_obs", g.ints("critic_columns", p.critic_columns)},
                          "critic_obs");
    auto* gather_axis = gather->add_attribute();
    gather_axis->set_name("axis");
    gather_axis->set_type(onnx::AttributeProto::INT);
    gather_axis->set_i(1);
    g.mlp("critic_obs", p.critic, "critic", p.activation, "quantiles");
  }

  try {
    onnx::checker::check_model(model);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("ONNX checker rejected the model: ") + e.what());
  }
  std::string bytes;
  if (!model.SerializeToString(&bytes)) throw std::runtime_error(path + ": cannot encode ONNX");
  write_file_atomically(path, bytes);
}

}  // namespace dppo
