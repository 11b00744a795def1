# The Python module `dppo`: build/python/dppo (the package) with its extension _dppo, usable as
#   PYTHONPATH=build/python /usr/bin/python3 -c "import dppo"
# It needs pybind11, the Python headers, numpy and Debian's python3-torch, whose libtorch is the
# very LibTorch the library links (tensors cross the boundary as they are). Skipped, with a
# message, where one of them is missing.
# Debian's interpreter, whose python3-torch is the LibTorch linked here (another python3 may be
# first on PATH); -DDPPO_PYTHON=... picks another
set(DPPO_PYTHON /usr/bin/python3 CACHE FILEPATH "the Python interpreter the module is built for")
set(Python3_EXECUTABLE ${DPPO_PYTHON} CACHE FILEPATH "" FORCE)
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
find_library(DPPO_TORCH_PYTHON torch_python HINTS ${TORCH_INSTALL_PREFIX}/lib)
set(DPPO_PYTHON_MISSING "")
if(NOT Python3_FOUND)
  set(DPPO_PYTHON_MISSING "python3-dev")
elseif(NOT pybind11_FOUND)
  set(DPPO_PYTHON_MISSING "pybind11-dev")
elseif(NOT DPPO_TORCH_PYTHON)
  set(DPPO_PYTHON_MISSING "libtorch_python (libtorch-dev)")
else()
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, torch"
                  RESULT_VARIABLE DPPO_PYTHON_IMPORTS OUTPUT_QUIET ERROR_QUIET)
  if(NOT DPPO_PYTHON_IMPORTS EQUAL 0)
    set(DPPO_PYTHON_MISSING "numpy or torch for ${Python3_EXECUTABLE}")
  endif()
endif()
if(DPPO_PYTHON_MISSING)
  message(STATUS "dppo: Python module skipped (missing ${DPPO_PYTHON_MISSING})")
  return()
endif()

include(GNUInstallDirs)
set(DPPO_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/dppo)
pybind11_add_module(dppo_python MODULE envs.cc risk.cc checkpoints.cc module.cc)
set_target_properties(dppo_python PROPERTIES OUTPUT_NAME _dppo LIBRARY_OUTPUT_DIRECTORY
                                             ${DPPO_PYTHON_DIR})
target_link_libraries(dppo_python PRIVATE dppo ${DPPO_TORCH_PYTHON})
target_include_directories(dppo_python PRIVATE ${PROJECT_SOURCE_DIR})
target_precompile_headers(dppo_python PRIVATE <torch/torch.h>)
# the package's Python files beside the extension
file(GLOB DPPO_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dppo/*.py)
foreach(f ${DPPO_PY_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${DPPO_PYTHON_DIR}/${name} COPYONLY)
endforeach()
# cmake --install build [--prefix P]: P/lib/python3.X/dist-packages/dppo (Debian's python3 reads
# /usr/local/lib/python3.X/dist-packages)
install(DIRECTORY ${DPPO_PYTHON_DIR} DESTINATION
        lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)

if(DPPO_BUILD_TESTS AND BUILD_TESTING)
  add_test(NAME Python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Python.pytest PROPERTIES ENVIRONMENT
                       "PYTHONPATH=${PROJECT_BINARY_DIR}/python;DPPO_BINARY=$<TARGET_FILE:dppo_cli>"
                       TIMEOUT 900)
endif()
