# curv_process_memory: the memory policy of a `curv` process (process_memory.h), a static library
# linked by the `curv` command and by curv_bench, whose children must cost what `curv estimate`
# costs. Static, and one object file: the replaced operator new comes in with use_policy. It uses
# libcurv's huge-page hint (a private header-only helper), and links no libcurv: curv_bench links
# libcurv's objects, the `curv` command the shared library.
add_library(curv_process_memory STATIC process_memory.cpp)
target_include_directories(curv_process_memory PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(curv_process_memory PRIVATE curv_detail_headers curv_warnings)
