# What the `curv` command and the Python module share: the option tables of their jobs (names,
# help, defaults and checks in one place) and the render request's camera and settings. A static
# library of the build, not installed.
add_library(curv_frontend STATIC options.cpp)
target_include_directories(curv_frontend PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(curv_frontend PUBLIC curv::curv curv::segment curv::render
                      PRIVATE curv_warnings)
