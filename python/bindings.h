// The parts of the Python module `_dppo`, one function per file (module.cc joins them).
#pragma once

#include <pybind11/pybind11.h>

namespace dppo {

void bind_envs(pybind11::module_& m);         // envs.cc: the tasks as vectorised envs
void bind_risk(pybind11::module_& m);         // risk.cc: risk metrics, value losses, targets
void bind_checkpoints(pybind11::module_& m);  // checkpoints.cc: checkpoints and exports

}  // namespace dppo
