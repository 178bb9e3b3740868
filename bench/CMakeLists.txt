# curv_bench: estimator timings per million vertices, peak memory, ratios to rusinkiewicz
# (see docs/performance.md), and `curv_bench --check` (robust results independent of the thread
# count and of the kernels' vector width), which is registered as a test. No timing thresholds.
# curv_process_memory: the memory policy of the `curv` command, so the children measure it.
# curv_objects (libcurv's object files, internals reachable): --check selects the robust kernels'
# vector width (curv::detail::set_kernel_isa, src/curv/estimators/robust_kernels.h).
add_executable(curv_bench curv_bench.cpp)
target_link_libraries(curv_bench PRIVATE curv_objects curv_process_memory curv_warnings)
target_compile_definitions(curv_bench PRIVATE CURV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
if(CURV_BUILD_TESTS)
  enable_testing()
  add_test(NAME curv_bench_check COMMAND curv_bench --check)
  set_tests_properties(curv_bench_check PROPERTIES TIMEOUT 600)
endif()
