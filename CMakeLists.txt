cmake_minimum_required(VERSION 3.25)
project(curv VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Robust statistical curvature estimation on discretized surfaces")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CURV_WERROR "Treat warnings as errors" ON)
option(CURV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CURV_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(CURV_BUILD_BENCH "Build the benchmark executable curv_bench (bench/)" ON)
# Components on top of libcurv (which needs Eigen, nanoflann, OpenMP and Qhull only): libcurv alone
# is -DCURV_BUILD_SEGMENT=OFF -DCURV_BUILD_RENDER=OFF -DCURV_BUILD_APPS=OFF -DCURV_BUILD_TESTS=OFF
# -DCURV_BUILD_BENCH=OFF.
option(CURV_BUILD_SEGMENT "Build the segmentation library (segment/)" ON)
option(CURV_BUILD_RENDER "Build the line-drawing renderer (render/: OSMesa, OpenImageIO, GLM)" ON)
option(CURV_BUILD_APPS
       "Build the curv tool and its report (apps/, report/: CLI11, nlohmann_json; segment, render)"
       ON)
option(CURV_BUILD_PYTHON
       "Build the Python package curv (python/: pybind11, numpy) into <build>/python" ON)
if(CURV_BUILD_PYTHON AND NOT CURV_BUILD_APPS)
  message(FATAL_ERROR "CURV_BUILD_PYTHON needs CURV_BUILD_APPS (it shares the command's options)")
endif()
if(CURV_BUILD_APPS AND NOT (CURV_BUILD_SEGMENT AND CURV_BUILD_RENDER))
  message(FATAL_ERROR "CURV_BUILD_APPS needs CURV_BUILD_SEGMENT and CURV_BUILD_RENDER")
endif()
# The libFuzzer targets of fuzz/ (the readers and the command's option parsing), built from the
# project's own targets in a build of their own, where every translation unit is instrumented:
# scripts/fuzz.sh configures it (build-fuzz).
option(CURV_BUILD_FUZZ "Build the libFuzzer targets (fuzz/; clang, ASan + UBSan everywhere)" OFF)
if(CURV_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CURV_BUILD_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  if(CURV_SANITIZE OR NOT CURV_BUILD_APPS)
    message(FATAL_ERROR "CURV_BUILD_FUZZ brings its own sanitizers (no CURV_SANITIZE) and needs "
                        "CURV_BUILD_APPS (the option parser's target)")
  endif()
endif()
if((CURV_BUILD_TESTS OR CURV_BUILD_BENCH) AND NOT CURV_BUILD_APPS)
  message(FATAL_ERROR
          "CURV_BUILD_TESTS and CURV_BUILD_BENCH need CURV_BUILD_APPS (they run the curv binary)")
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Dependencies, found as ../shared/reference/stack.md records for Debian 12.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED CONFIG)  # reports 1.4.2 for Debian's 1.4.3
find_package(OpenMP REQUIRED)
find_package(Qhull REQUIRED CONFIG)
if(CURV_BUILD_APPS)
  find_package(CLI11 REQUIRED CONFIG)
  find_package(nlohmann_json 3.11 REQUIRED CONFIG)
endif()
if(CURV_BUILD_RENDER)
  find_package(PkgConfig REQUIRED)
endif()
if(CURV_BUILD_TESTS)
  # OpenMesh serves only as an oracle for the readers' tests. It exports un-namespaced targets;
  # wrap them once, as system includes so its -Wmaybe-uninitialized noise at -O3 cannot break
  # -Werror.
  find_package(OpenMesh REQUIRED CONFIG)   # no version file: never ask for a version
  add_library(curv_openmesh INTERFACE)
  get_target_property(_om_inc OpenMeshCore INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(curv_openmesh SYSTEM INTERFACE ${_om_inc})
  target_link_libraries(curv_openmesh INTERFACE OpenMeshCore)
  target_compile_definitions(curv_openmesh INTERFACE _USE_MATH_DEFINES)
endif()

# Warnings for the project's own targets.
add_library(curv_warnings INTERFACE)
target_compile_options(curv_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion
                       # g++ 12 at -O3 reports false -Wrestrict on std::string concatenation
                       # (GCC bug 105651): keep it from failing -Werror builds.
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(CURV_WERROR)
  target_compile_options(curv_warnings INTERFACE -Werror)
endif()
if(CURV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CURV_BUILD_FUZZ)
  # Every translation unit of the build, the libraries' and the targets' alike, is instrumented
  # for libFuzzer's coverage and checked by ASan + UBSan; UB aborts (no recovery) so the fuzzer
  # saves the input. -O1 (after the build type's flags, so it wins) with frame pointers and debug
  # info for readable reports; configure it as Debug so that assertions stay on.
  add_compile_options(-O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(cmake/CurvLibrary.cmake)
# Installed binaries find the installed libraries beside them.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
add_subdirectory(libcurv)
if(CURV_BUILD_SEGMENT)
  add_subdirectory(segment)
endif()
if(CURV_BUILD_RENDER)
  add_subdirectory(render)
endif()
if(CURV_BUILD_APPS)
  add_subdirectory(frontend)
  add_subdirectory(report)
  add_subdirectory(apps)
endif()
if(CURV_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(CURV_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(CURV_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(CURV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(examples)  # compiled (and run) so the library users' example stays current
endif()

# find_package(curv) support for other CMake projects.
include(CMakePackageConfigHelpers)
install(EXPORT curvTargets NAMESPACE curv:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/curv)
configure_package_config_file(cmake/curvConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/curvConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/curv)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/curvConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/curvConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/curvConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/curv)
# pkg-config support (libcurv): relocatable, the prefix found from the file's own place.
file(RELATIVE_PATH CURV_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" CURV_PC_TO_PREFIX "${CURV_PC_TO_PREFIX}")
configure_file(cmake/curv.pc.in ${CMAKE_CURRENT_BINARY_DIR}/curv.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/curv.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
