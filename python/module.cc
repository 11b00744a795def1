// The extension `dppo._dppo`; the package dppo (python/dppo/) is what users import.
#include <torch/csrc/utils/pybind.h>

#include "dppo/util/field.h"
#include "python/bindings.h"

PYBIND11_MODULE(_dppo, m) {
  m.doc() = "dppo's C++ library: tasks as vectorised envs, risk metrics, value losses, checkpoints";
  // bad config input: a ValueError naming the file or source, the key and what was expected
  pybind11::register_exception<dppo::ConfigError>(m, "ConfigError", PyExc_ValueError);
  dppo::bind_envs(m);
  dppo::bind_risk(m);
  dppo::bind_checkpoints(m);
}
