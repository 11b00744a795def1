// The extension `dppo._dppo`; the package dppo (python/dppo/) is what users import.
#include <torch/csrc/utils/pybind.h>

#include <new>
#include <stdexcept>

#include "dppo/util/field.h"
#include "python/bindings.h"

namespace {

void raise(const char* name, const char* what) {
  const auto cls = pybind11::module_::import("dppo.errors").attr(name);
  PyErr_SetString(cls.ptr(), what);
}

// Every C++ exception as a dppo.errors class (python/dppo/errors.py) with the C++ text: a bad
// argument is an ArgumentError (a ValueError), anything else a LibraryError (a RuntimeError);
// LibTorch's errors without their C++ backtrace.
void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const pybind11::error_already_set&) {
    throw;
  } catch (const pybind11::type_error& e) {
    raise("ArgumentTypeError", e.what());
  } catch (const pybind11::builtin_exception&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;  // pybind11's MemoryError
  } catch (const dppo::ConfigError& e) {
    raise("ConfigError", e.what());
  } catch (const std::logic_error& e) {  // invalid_argument, out_of_range, domain_error, ...
    raise("ArgumentError", e.what());
  } catch (const c10::Error& e) {
    raise("LibraryError", e.what_without_backtrace());
  } catch (const std::exception& e) {
    raise("LibraryError", e.what());
  }
}

}  // namespace

PYBIND11_MODULE(_dppo, m) {
  m.doc() = "dppo's C++ library: tasks as vectorised envs, risk metrics, value losses, checkpoints";
  pybind11::register_exception_translator(&translate);
  dppo::bind_envs(m);
  dppo::bind_risk(m);
  dppo::bind_checkpoints(m);
}
