// dppo's batched environments for Python: every registered task, configured as `dppo train`
// configures it, stepped with the GIL released. Arrays come back as fresh numpy arrays (one copy
// per step of the whole batch, never a Python object per env); the Gymnasium-style dicts are made
// in dppo/envs.py.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dppo/config/config_file.h"
#include "dppo/config/task_registry.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace dppo {
namespace {

template <typename T>
py::array_t<T> array_copy(std::span<const T> values, std::vector<py::ssize_t> shape) {
  py::array_t<T> out(shape);
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

class PyVectorEnv {
 public:
  PyVectorEnv(const std::string& task, int num_envs, const std::optional<std::string>& config_path,
              const std::vector<std::string>& overrides, int threads, bool evaluation,
              std::optional<double> beta) {
    if (num_envs < 1)
      throw std::invalid_argument("num_envs: expected >= 1, got " + std::to_string(num_envs));
    if (threads < 1) throw std::invalid_argument("threads: expected >= 1");
    check_task(task);
    config_.task = task;
    if (config_path) {
      apply_config_file(config_, *config_path);
      if (config_.task != task) {
        throw ConfigError(*config_path + ": key 'task': the file is for '" + config_.task +
                          "', make_env was asked for '" + task + "'");
      }
    }
    for (const auto& o : overrides) apply_override(config_, o);
    validate(config_);
    if (beta) check_beta(*beta, "beta");
    config_.env.num_threads = threads;
    TaskOptions options{.evaluation = evaluation, .beta = beta};
    env_ = make_task(config_, options, num_envs);
    pool_ = dynamic_cast<EnvPool*>(env_.get());
  }

  const EnvSpec& spec() const { return env_->spec(); }
  int num_envs() const { return env_->num_envs(); }
  std::string config_toml() const { return to_toml(config_); }
  std::string task() const { return config_.task; }

  py::array_t<float> reset(uint64_t seed) {
    const auto lock = lock_env();
    {
      py::gil_scoped_release release;
      env_->reset(seed);
    }
    return obs();
  }

  py::tuple step(const py::array& given) {
    if (!given.dtype().is(py::dtype::of<float>())) {
      throw py::type_error("actions: expected dtype float32, got " +
                           py::str(given.dtype()).cast<std::string>());
    }
    const auto actions = py::array_t<float, py::array::c_style>::ensure(given);
    check_actions(actions);
    const auto lock = lock_env();
    {
      py::gil_scoped_release release;
      env_->step({actions.data(), static_cast<size_t>(actions.size())});
    }
    const auto n = static_cast<py::ssize_t>(num_envs());
    return py::make_tuple(obs(), array_copy<float>(env_->rewards(), {n}),
                          array_copy<uint8_t>(env_->terminated(), {n}),
                          array_copy<uint8_t>(env_->timed_out(), {n}),
                          array_copy<float>(env_->final_obs(), {n, spec().num_obs}), episodes());
  }

  py::array_t<float> obs() const {
    return array_copy<float>(env_->obs(), {num_envs(), spec().num_obs});
  }

  // beta of every env, as its observation holds it
  py::array_t<double> betas() const {
    if (spec().beta_column < 0) throw std::invalid_argument(task() + " has no beta");
    py::array_t<double> out(num_envs());
    const auto o = env_->obs();
    for (int i = 0; i < num_envs(); ++i) {
      out.mutable_at(i) = o[static_cast<size_t>(i) * spec().num_obs + spec().beta_column];
    }
    return out;
  }

  // one beta per env (nullopt: drawn again as in training), checked against the metric's range
  void fix_betas(const std::vector<std::optional<double>>& betas) {
    if (static_cast<int>(betas.size()) != num_envs()) {
      throw std::invalid_argument("betas: expected " + std::to_string(num_envs()) +
                                  " values, got " + std::to_string(betas.size()));
    }
    for (size_t i = 0; i < betas.size(); ++i) {
      if (betas[i]) check_beta(*betas[i], "betas[" + std::to_string(i) + "]");
    }
    const auto lock = lock_env();
    for (int i = 0; i < num_envs(); ++i) pool_->fix_beta(i, betas[i]);
  }

  BetaRange beta_range() const { return config_.risk.range(); }
  void set_trained_steps(int64_t steps) {
    const auto lock = lock_env();
    env_->set_trained_steps(steps);
  }

 private:
  // a held beta: finite and in the metric's valid range
  void check_beta(double b, const std::string& name) const {
    const BetaRange valid = valid_range(config_.risk.metric);
    if (!std::isfinite(b) || b < valid.min || b > valid.max) {
      throw std::invalid_argument(
          name + " = " + std::to_string(b) + ": outside " + to_string(config_.risk.metric) +
          "'s valid range [" + std::to_string(valid.min) + ", " + std::to_string(valid.max) + "]");
    }
  }

  // One env is used by one thread at a time: a second thread's reset or step waits for the
  // first's to end (the envs' state is not made for two writers). The wait releases the GIL,
  // which the first thread needs to hand its results back.
  std::unique_lock<std::mutex> lock_env() {
    py::gil_scoped_release release;
    return std::unique_lock<std::mutex>(mutex_);
  }

  void check_actions(const py::array_t<float, py::array::c_style>& a) const {
    const auto na = spec().num_actions;
    if (a.ndim() != 2 || a.shape(0) != num_envs() || a.shape(1) != na) {
      std::string got;
      for (py::ssize_t d = 0; d < a.ndim(); ++d)
        got += (d ? ", " : "") + std::to_string(a.shape(d));
      throw std::invalid_argument("actions: expected shape (" + std::to_string(num_envs()) + ", " +
                                  std::to_string(na) + "), got (" + got + ")");
    }
    const float* p = a.data();
    for (py::ssize_t k = 0; k < a.size(); ++k) {
      if (!std::isfinite(p[k])) {
        throw std::invalid_argument("actions: not finite at env " + std::to_string(k / na) +
                                    ", column " + std::to_string(k % na));
      }
    }
  }

  // the episodes that ended at this step: env index, return, length and the task's metrics
  py::dict episodes() {
    const auto finished = env_->take_finished_episodes();
    const auto m = static_cast<py::ssize_t>(finished.size());
    const auto& names = spec().episode_metrics;
    py::array_t<int64_t> envs(m), lengths(m);
    py::array_t<double> returns(m);
    py::array_t<double> metrics({m, static_cast<py::ssize_t>(names.size())});
    for (py::ssize_t k = 0; k < m; ++k) {
      const auto& e = finished[k];
      envs.mutable_at(k) = e.env, lengths.mutable_at(k) = e.length;
      returns.mutable_at(k) = e.episode_return;
      for (size_t j = 0; j < names.size(); ++j) metrics.mutable_at(k, j) = e.metrics[j];
    }
    py::dict out;
    out["env"] = envs, out["r"] = returns, out["l"] = lengths, out["metrics"] = metrics;
    return out;
  }

  std::mutex mutex_;
  TrainConfig config_;
  std::unique_ptr<VecEnv> env_;
  EnvPool* pool_ = nullptr;
};

}  // namespace

void bind_envs(py::module_& m) {
  m.def("task_names", &task_names, "The names of the registered tasks.");
  py::class_<BetaRange>(m, "BetaRange")
      .def_readonly("min", &BetaRange::min)
      .def_readonly("max", &BetaRange::max)
      .def("__repr__", [](const BetaRange& r) {
        return "BetaRange(" + std::to_string(r.min) + ", " + std::to_string(r.max) + ")";
      });
  py::class_<PyVectorEnv>(m, "_VectorEnv")
      .def(py::init<const std::string&, int, const std::optional<std::string>&,
                    const std::vector<std::string>&, int, bool, std::optional<double>>(),
           py::arg("task"), py::arg("num_envs"), py::arg("config"), py::arg("overrides"),
           py::arg("threads"), py::arg("evaluation"), py::arg("beta"))
      .def_property_readonly("num_envs", &PyVectorEnv::num_envs)
      .def_property_readonly("num_obs", [](const PyVectorEnv& e) { return e.spec().num_obs; })
      .def_property_readonly("num_actions",
                             [](const PyVectorEnv& e) { return e.spec().num_actions; })
      .def_property_readonly("beta_column",
                             [](const PyVectorEnv& e) { return e.spec().beta_column; })
      .def_property_readonly("action_bound",
                             [](const PyVectorEnv& e) { return e.spec().action_bound; })
      .def_property_readonly("obs_bound", [](const PyVectorEnv& e) { return e.spec().obs_bound; })
      .def_property_readonly("max_episode_steps",
                             [](const PyVectorEnv& e) { return e.spec().max_episode_steps; })
      .def_property_readonly("episode_metrics",
                             [](const PyVectorEnv& e) { return e.spec().episode_metrics; })
      .def_property_readonly("task", &PyVectorEnv::task)
      .def_property_readonly("config_toml", &PyVectorEnv::config_toml)
      .def_property_readonly("beta_range", &PyVectorEnv::beta_range)
      .def("reset", &PyVectorEnv::reset, py::arg("seed"))
      .def("step", &PyVectorEnv::step, py::arg("actions"))
      .def("obs", &PyVectorEnv::obs)
      .def("betas", &PyVectorEnv::betas)
      .def("fix_betas", &PyVectorEnv::fix_betas, py::arg("betas"))
      .def("set_trained_steps", &PyVectorEnv::set_trained_steps, py::arg("steps_per_env"));
}

}  // namespace dppo
