cmake_minimum_required(VERSION 3.22)
project(dppo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Torch REQUIRED)
find_package(mujoco REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(ONNX REQUIRED)

file(GLOB_RECURSE DPPO_SOURCES CONFIGURE_DEPENDS src/dppo/*.cc)
list(FILTER DPPO_SOURCES EXCLUDE REGEX "src/dppo/viz/")
# the robot model file is compiled into the library (no install paths to find at run time)
set(DPPO_ROBOT_XML ${CMAKE_SOURCE_DIR}/src/dppo/tasks/locomotion/anymal_c.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DPPO_ROBOT_XML})
file(READ ${DPPO_ROBOT_XML} DPPO_ROBOT_XML_TEXT)
configure_file(cmake/robot_xml.cc.in ${CMAKE_BINARY_DIR}/generated/robot_xml.cc @ONLY)
add_library(dppo STATIC ${DPPO_SOURCES} ${CMAKE_BINARY_DIR}/generated/robot_xml.cc)
target_include_directories(dppo PUBLIC src)
target_link_libraries(dppo PUBLIC ${TORCH_LIBRARIES} mujoco::mujoco tomlplusplus::tomlplusplus
                                  Threads::Threads onnx onnx_proto)
target_compile_options(dppo PUBLIC -Wall -Wextra -Wno-unused-parameter)
# LibTorch headers cost ~15 s per file; one precompiled header serves the library, app and tests.
target_precompile_headers(dppo PRIVATE <torch/torch.h>)

# the viewer and recorder: OpenGL (GLFW windows, EGL without a display) kept out of the core
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL)
file(GLOB DPPO_VIZ_SOURCES CONFIGURE_DEPENDS src/dppo/viz/*.cc)
add_library(dppo_viz STATIC ${DPPO_VIZ_SOURCES})
target_link_libraries(dppo_viz PUBLIC dppo glfw OpenGL::EGL)
target_precompile_headers(dppo_viz REUSE_FROM dppo)

file(GLOB DPPO_APP_SOURCES CONFIGURE_DEPENDS apps/*.cc)
add_executable(dppo_cli ${DPPO_APP_SOURCES})
set_target_properties(dppo_cli PROPERTIES OUTPUT_NAME dppo)
target_link_libraries(dppo_cli PRIVATE dppo_viz CLI11::CLI11)
target_precompile_headers(dppo_cli REUSE_FROM dppo)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()

# the runtime example needs nothing but the standard library and the runtime header
add_executable(runtime_control_loop examples/runtime_control_loop.cc)
target_include_directories(runtime_control_loop PRIVATE src)
set_target_properties(runtime_control_loop PROPERTIES RUNTIME_OUTPUT_DIRECTORY examples)
