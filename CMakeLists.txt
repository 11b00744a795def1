cmake_minimum_required(VERSION 3.22)
project(dppo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# the viewer and recorder need OpenGL; training, evaluation, export and the core tests do not
option(DPPO_WITH_VIZ "build dppo play / record (GLFW, EGL)" ON)
# tests and benchmarks when dppo is the top-level project, not when it is embedded
string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" DPPO_TOP_LEVEL)
option(DPPO_BUILD_TESTS "build the tests" ${DPPO_TOP_LEVEL})
option(DPPO_BUILD_BENCHMARKS "build the benchmarks" ${DPPO_TOP_LEVEL})
# the Python module `dppo` (pybind11, numpy, Debian's python3-torch): on where they are found
option(DPPO_WITH_PYTHON "build the Python module (build/python/dppo)" ON)

if(NOT DPPO_TOP_LEVEL)
  # embedded: the dependencies' imported targets must be visible where dppo::dppo is linked
  set(CMAKE_FIND_PACKAGE_TARGETS_GLOBAL ON)
endif()
find_package(Torch REQUIRED)
find_package(mujoco REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# LibTorch's parallel loops in our kernels (src/dppo/util/parallel.h): its OpenMP runtime
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(ONNX REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Protobuf REQUIRED)
find_package(Boost REQUIRED)
# distributed training: c10d's ProcessGroupGloo is in libtorch_cpu, its headers need Gloo's
find_path(GLOO_INCLUDE_DIR gloo/algorithm.h REQUIRED)
find_library(GLOO_LIBRARY gloo REQUIRED)

# ccache caches files compiled with GCC's precompiled header only when the preprocessed output
# names the header (-fpch-preprocess) and it may ignore the header's defines and time macros
# (CCACHE_SLOPPINESS, set by scripts/build.sh); without both every such file is uncacheable
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fpch-preprocess)
endif()

file(GLOB_RECURSE DPPO_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/dppo/*.cc)
list(FILTER DPPO_SOURCES EXCLUDE REGEX "src/dppo/viz/|tensorboard_writer.cc|util/files.cc")
# TensorBoard event files: TensorBoard's messages (proto/tensorboard/event.proto) compiled by
# protoc, and their writer, in a library of their own (no LibTorch, no precompiled header)
add_library(dppo_events STATIC ${PROJECT_SOURCE_DIR}/src/dppo/runner/tensorboard_writer.cc
                               ${PROJECT_SOURCE_DIR}/src/dppo/util/files.cc)
set(DPPO_PROTO_OUT ${PROJECT_BINARY_DIR}/generated)  # gives generated/proto/tensorboard/*.pb.*
file(MAKE_DIRECTORY ${DPPO_PROTO_OUT})
protobuf_generate(TARGET dppo_events LANGUAGE cpp
                  PROTOS ${PROJECT_SOURCE_DIR}/proto/tensorboard/event.proto
                  IMPORT_DIRS ${PROJECT_SOURCE_DIR}/proto PROTOC_OUT_DIR ${DPPO_PROTO_OUT})
target_include_directories(dppo_events PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                              $<INSTALL_INTERFACE:include>
                                       PRIVATE ${DPPO_PROTO_OUT})
target_link_libraries(dppo_events PUBLIC protobuf::libprotobuf PRIVATE Boost::headers)
target_compile_options(dppo_events PRIVATE -Wall -Wextra -Wno-unused-parameter)
# the robot files are compiled into the library (no install paths to find at run time); the two
# files from legged_gym are checked against the sha256 of their provenance
# (assets/robots/anymal_c/README.md) where they are read
set(DPPO_ROBOT_DIR ${PROJECT_SOURCE_DIR}/src/dppo/tasks/locomotion)
set(DPPO_ASSETS ${PROJECT_SOURCE_DIR}/assets/robots/anymal_c)
foreach(asset "anymal_c.urdf;f94f7fee1dedfda4face86c864a1db255c0c198f5ce685ce3ba0395c50306186"
              "anydrive_v3_lstm.pt;21e596737788d7328f28513643e88775a62ef60bf31bdbd0b8fc796928bdb135")
  list(GET asset 0 name)
  list(GET asset 1 expected)
  file(SHA256 ${DPPO_ASSETS}/${name} actual)
  if(NOT actual STREQUAL expected)
    message(FATAL_ERROR "${DPPO_ASSETS}/${name}: sha256 ${actual}, expected ${expected} "
                        "(legged_gym's file, assets/robots/anymal_c/README.md)")
  endif()
endforeach()
set(DPPO_ANYDRIVE_SHA256 21e596737788d7328f28513643e88775a62ef60bf31bdbd0b8fc796928bdb135)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DPPO_ROBOT_DIR}/anymal_c.xml
             ${DPPO_ROBOT_DIR}/anymal_c_like.xml ${DPPO_ASSETS}/anydrive_v3_lstm.pt
             ${DPPO_ASSETS}/anymal_c.urdf)
file(READ ${DPPO_ROBOT_DIR}/anymal_c.xml DPPO_ANYMAL_C_XML_TEXT)
file(READ ${DPPO_ROBOT_DIR}/anymal_c_like.xml DPPO_ANYMAL_C_LIKE_XML_TEXT)
file(READ ${DPPO_ASSETS}/anydrive_v3_lstm.pt DPPO_ANYDRIVE_HEX HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," DPPO_ANYDRIVE_BYTES "${DPPO_ANYDRIVE_HEX}")
configure_file(cmake/robot_assets.cc.in ${PROJECT_BINARY_DIR}/generated/robot_assets.cc @ONLY)
add_library(dppo STATIC ${DPPO_SOURCES} ${PROJECT_BINARY_DIR}/generated/robot_assets.cc)
add_library(dppo::dppo ALIAS dppo)
target_include_directories(dppo PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                       $<INSTALL_INTERFACE:include>)
target_link_libraries(dppo PUBLIC ${TORCH_LIBRARIES} mujoco::mujoco tomlplusplus::tomlplusplus
                                  Threads::Threads onnx onnx_proto nlohmann_json::nlohmann_json
                                  dppo_events ${GLOO_LIBRARY})
target_include_directories(dppo PRIVATE ${GLOO_INCLUDE_DIR})
target_compile_options(dppo PUBLIC -Wall -Wextra -Wno-unused-parameter)
# position-independent code, so that the Python module (python/) can link the library into a
# shared object; its users compile with -fPIC too, as the precompiled header they reuse was
set_target_properties(dppo dppo_events PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(dppo INTERFACE -fPIC)
# LibTorch headers cost ~15 s per file; one precompiled header serves the library, app and tests.
target_precompile_headers(dppo PRIVATE <torch/torch.h>)
# the one file that runs at::parallel_for: compiled with OpenMP (the team is made by the header
# template's pragma), without the header above (which was compiled without OpenMP)
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/dppo/util/parallel.cc PROPERTIES
                            COMPILE_OPTIONS "${OpenMP_CXX_FLAGS}" SKIP_PRECOMPILE_HEADERS ON)
target_link_libraries(dppo PUBLIC ${OpenMP_CXX_LIBRARIES})
# the actuator network's activations: with fast math, GCC vectorises its exp loops with glibc's
# vector math (libmvec: math.h declares it under __FAST_MATH__); -fopenmp-simd honours the
# loops' `omp simd` without the OpenMP runtime; every input of the network is finite
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/dppo/tasks/locomotion/lstm_actuator.cc
                            PROPERTIES COMPILE_OPTIONS "-ffast-math;-fopenmp-simd")

file(GLOB DPPO_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/*.cc)
if(DPPO_WITH_VIZ)
  # the viewer and recorder: OpenGL (GLFW windows, EGL without a display) kept out of the core
  find_package(glfw3 REQUIRED)
  find_package(OpenGL REQUIRED COMPONENTS EGL)
  file(GLOB DPPO_VIZ_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/dppo/viz/*.cc)
  add_library(dppo_viz STATIC ${DPPO_VIZ_SOURCES})
  add_library(dppo::dppo_viz ALIAS dppo_viz)
  target_link_libraries(dppo_viz PUBLIC dppo glfw OpenGL::EGL)
  target_precompile_headers(dppo_viz REUSE_FROM dppo)
else()
  list(FILTER DPPO_APP_SOURCES EXCLUDE REGEX "apps/view_commands.cc")
endif()

add_executable(dppo_cli ${DPPO_APP_SOURCES})
set_target_properties(dppo_cli PROPERTIES OUTPUT_NAME dppo)
target_link_libraries(dppo_cli PRIVATE dppo CLI11::CLI11)
if(DPPO_WITH_VIZ)
  target_link_libraries(dppo_cli PRIVATE dppo_viz)
  target_compile_definitions(dppo_cli PRIVATE DPPO_WITH_VIZ)
endif()
target_precompile_headers(dppo_cli REUSE_FROM dppo)
# the quadruped's model file from its URDF (tools/urdf_to_mjcf.cc)
add_executable(urdf_to_mjcf tools/urdf_to_mjcf.cc)
target_link_libraries(urdf_to_mjcf PRIVATE dppo)
# `dppo --version`: the version and the commit it was built from (read when CMake configures,
# which scripts/build.sh does at every build)
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE DPPO_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DPPO_GIT_COMMIT)
  set(DPPO_GIT_COMMIT unknown)
endif()
# `dppo report` runs scripts/report/report.py with the Python that has matplotlib (Debian's)
set(DPPO_REPORT_PYTHON /usr/bin/python3 CACHE FILEPATH "the Python `dppo report` runs")
set_source_files_properties(${PROJECT_SOURCE_DIR}/apps/report_command.cc PROPERTIES
                            COMPILE_DEFINITIONS
                            "DPPO_REPORT_PYTHON=\"${DPPO_REPORT_PYTHON}\";DPPO_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
set_source_files_properties(${PROJECT_SOURCE_DIR}/apps/main.cc PROPERTIES COMPILE_DEFINITIONS
                            "DPPO_VERSION=\"${PROJECT_VERSION}\";DPPO_GIT_COMMIT=\"${DPPO_GIT_COMMIT}\"")

if(DPPO_BUILD_TESTS)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
endif()
if(DPPO_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

if(DPPO_WITH_PYTHON)
  add_subdirectory(python)
endif()

# the runtime example needs nothing but the standard library and the runtime header
add_executable(runtime_control_loop examples/runtime_control_loop.cc)
target_include_directories(runtime_control_loop PRIVATE ${PROJECT_SOURCE_DIR}/src)
set_target_properties(runtime_control_loop PROPERTIES RUNTIME_OUTPUT_DIRECTORY examples)

include(cmake/install.cmake)
