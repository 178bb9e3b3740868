# libFuzzer targets for curv's input readers: a standalone project (clang only), apart from the main
# build so its sanitizer flags reach nothing else.
#   cmake -S fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
#   cmake --build build-fuzz
# scripts/fuzz.sh does both and runs the targets. Needs Debian's clang and libclang-rt-14-dev.
cmake_minimum_required(VERSION 3.25)
project(curv_fuzz LANGUAGES C CXX DESCRIPTION "libFuzzer targets for curv's readers")

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "curv_fuzz needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "-DCMAKE_C_COMPILER=clang")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

get_filename_component(CURV_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)

# Every translation unit, project and target alike, is instrumented for coverage and checked by
# ASan + UBSan; UB aborts (no recovery) so the fuzzer saves the input. Optimised a little for
# speed, with frame pointers and debug info for readable reports.
set(CURV_FUZZ_SANITIZERS address,undefined)
set(CURV_FUZZ_COMPILE_FLAGS -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,${CURV_FUZZ_SANITIZERS}
    -fno-sanitize-recover=undefined)

# The readers and what they need (the linker's answer: read*.cpp need MeshTopology, the surface
# helpers of surface.cpp, the status names of curvature.cpp and parallel_for of parallel.cpp, with
# OpenMP; the CSV readers are read_csv.cpp; the .seg reader's source file also writes, with
# atomic_file.cpp, write.cpp and its colormap.cpp).
set(CURV_READER_SOURCES
  ${CURV_ROOT}/libcurv/src/curv/io/read.cpp
  ${CURV_ROOT}/libcurv/src/curv/io/parse.cpp
  ${CURV_ROOT}/libcurv/src/curv/io/read_obj.cpp
  ${CURV_ROOT}/libcurv/src/curv/io/read_off.cpp
  ${CURV_ROOT}/libcurv/src/curv/io/read_ply.cpp
  ${CURV_ROOT}/libcurv/src/curv/io/read_stl.cpp
  ${CURV_ROOT}/libcurv/src/curv/io/read_xyz.cpp
  ${CURV_ROOT}/libcurv/src/curv/io/read_csv.cpp
  ${CURV_ROOT}/libcurv/src/curv/io/atomic_file.cpp
  ${CURV_ROOT}/libcurv/src/curv/io/write.cpp
  ${CURV_ROOT}/libcurv/src/curv/io/colormap.cpp
  ${CURV_ROOT}/libcurv/src/curv/core/curvature.cpp
  ${CURV_ROOT}/libcurv/src/curv/core/parallel.cpp
  ${CURV_ROOT}/libcurv/src/curv/core/surface.cpp
  ${CURV_ROOT}/libcurv/src/curv/core/topology.cpp)
add_library(curv_fuzz_readers STATIC ${CURV_READER_SOURCES})
target_include_directories(curv_fuzz_readers PUBLIC ${CURV_ROOT}/libcurv/include ${CURV_ROOT}/libcurv/src)
target_link_libraries(curv_fuzz_readers PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_options(curv_fuzz_readers PUBLIC ${CURV_FUZZ_COMPILE_FLAGS})

# Warnings as errors for the targets themselves (the library's own warnings are the main build's).
set(CURV_FUZZ_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)

set(CURV_FUZZ_TARGETS "")
function(curv_fuzz_target target source)
  set(exe fuzz_${target})
  add_executable(${exe} ${source})
  target_compile_definitions(${exe} PRIVATE CURV_FUZZ_TARGET="${target}")
  target_compile_options(${exe} PRIVATE ${CURV_FUZZ_WARNINGS})
  target_link_libraries(${exe} PRIVATE ${ARGN} curv_fuzz_readers)
  target_link_options(${exe} PRIVATE -fsanitize=fuzzer,${CURV_FUZZ_SANITIZERS})
  set(CURV_FUZZ_TARGETS ${CURV_FUZZ_TARGETS} ${target} PARENT_SCOPE)
endfunction()

foreach(t off obj ply_ascii ply_binary_le ply_binary_be stl_ascii stl_binary xyz)
  curv_fuzz_target(${t} fuzz_surface.cpp)
endforeach()
foreach(t curvature_csv truth_csv)
  curv_fuzz_target(${t} fuzz_csv.cpp)
endforeach()

# The .seg reader of segment/ (written alongside; the target is built once its sources exist).
set(CURV_SEG_SOURCES ${CURV_ROOT}/segment/src/curv/segment/seg_file.cpp ${CURV_ROOT}/segment/src/curv/segment/palette.cpp)
set(_seg_ok TRUE)
foreach(src ${CURV_SEG_SOURCES})
  if(NOT EXISTS ${src})
    set(_seg_ok FALSE)
  endif()
endforeach()
if(_seg_ok)
  add_library(curv_fuzz_seg_reader STATIC ${CURV_SEG_SOURCES})
  target_include_directories(curv_fuzz_seg_reader PUBLIC ${CURV_ROOT}/segment/include ${CURV_ROOT}/segment/src)
  target_link_libraries(curv_fuzz_seg_reader PUBLIC curv_fuzz_readers)
  curv_fuzz_target(seg fuzz_seg.cpp curv_fuzz_seg_reader)
else()
  message(WARNING "segment/src/curv/segment/seg_file.cpp or palette.cpp missing: no fuzz_seg target")
endif()

# The list scripts/fuzz.sh runs, one name a line.
list(JOIN CURV_FUZZ_TARGETS "\n" _targets_text)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${_targets_text}\n")
