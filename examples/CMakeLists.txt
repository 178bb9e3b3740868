# Programs for library users. The main build compiles them when CURV_BUILD_TESTS is on (so CI
# does), and runs them as tests. On their own, against an installed curv:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build build-examples && build-examples/estimate_sphere examples/fandisk.off
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(curv_examples CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(curv 0.1 REQUIRED)
endif()

add_executable(estimate_sphere estimate_sphere.cpp)
target_link_libraries(estimate_sphere PRIVATE curv::curv)

if(NOT CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  target_link_libraries(estimate_sphere PRIVATE curv_warnings)
  add_test(NAME example_estimate_sphere COMMAND estimate_sphere)
  add_test(NAME example_estimate_fandisk
           COMMAND estimate_sphere ${CMAKE_CURRENT_SOURCE_DIR}/fandisk.off)
endif()
