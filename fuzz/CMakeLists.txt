# libFuzzer targets for curv's input readers and the `curv` command's option parsing: a part of
# the main build, added by -DCURV_BUILD_FUZZ=ON (clang only), which also instruments every
# translation unit (top-level CMakeLists.txt):
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++
#         -DCMAKE_C_COMPILER=clang -DCURV_BUILD_FUZZ=ON -DCURV_BUILD_TESTS=OFF
#         -DCURV_BUILD_BENCH=OFF -DCURV_BUILD_PYTHON=OFF
#   cmake --build build-fuzz --target curv_fuzz_targets
# scripts/fuzz.sh does both and runs the targets. Needs Debian's clang and libclang-rt-14-dev.
#
# Why inside the main build, not a project of its own: the targets link the very library targets
# the command and the tests link (curv::curv, curv::segment, the command's objects), so no list
# of sources is kept here to fall behind the library's, and a configuration the library gets
# (definitions, dependencies, warnings) the fuzz build gets with it.

# Warnings as errors for the targets too.
set(CURV_FUZZ_TARGETS "")
add_custom_target(curv_fuzz_targets)
function(curv_fuzz_target target source)
  set(exe fuzz_${target})
  add_executable(${exe} ${source})
  set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_compile_definitions(${exe} PRIVATE CURV_FUZZ_TARGET="${target}")
  target_link_libraries(${exe} PRIVATE ${ARGN} curv_warnings)
  target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  add_dependencies(curv_fuzz_targets ${exe})
  set(CURV_FUZZ_TARGETS ${CURV_FUZZ_TARGETS} ${target} PARENT_SCOPE)
endfunction()

# The readers, through libcurv's exported API as tests/io reaches them.
foreach(t off obj ply_ascii ply_binary_le ply_binary_be stl_ascii stl_binary xyz)
  curv_fuzz_target(${t} fuzz_surface.cpp curv::curv)
endforeach()
foreach(t curvature_csv truth_csv)
  curv_fuzz_target(${t} fuzz_csv.cpp curv::curv)
endforeach()
# The .seg reader of segment/.
curv_fuzz_target(seg fuzz_seg.cpp curv::segment)
# The command line of `curv`: argument vectors parsed by the command's own app, each subcommand's
# option checks run (apps/command_line.h), no job.
curv_fuzz_target(options fuzz_options.cpp curv_app_objects)

# The list scripts/fuzz.sh runs, one name a line.
list(JOIN CURV_FUZZ_TARGETS "\n" _targets_text)
file(WRITE ${PROJECT_BINARY_DIR}/fuzz-targets.txt "${_targets_text}\n")
