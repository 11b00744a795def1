# A project that uses dppo as a library: through an installed package (find_package), or, with
# DPPO_SOURCE_DIR set, from dppo's source tree (add_subdirectory).
cmake_minimum_required(VERSION 3.22)
project(dppo_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
if(DPPO_SOURCE_DIR)
  add_subdirectory(${DPPO_SOURCE_DIR} dppo)
else()
  find_package(dppo REQUIRED)
endif()
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE dppo::dppo)
