# The `curv` command: one source file per subcommand, the command line they make
# (command_line.h) and main(), with the process's memory policy (process_memory/).
add_subdirectory(process_memory)
file(GLOB CURV_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CURV_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# Everything but main(), as object files: the command links them, and so does the option parser's
# fuzz target (fuzz/fuzz_options.cpp), which parses with the very same command line.
add_library(curv_app_objects OBJECT ${CURV_APP_SOURCES})
target_include_directories(curv_app_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(curv_app_objects
  PUBLIC curv::curv curv::segment curv::render curv::report curv_frontend curv_process_memory
         CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE curv_warnings)
add_executable(curv_app main.cpp)
set_target_properties(curv_app PROPERTIES OUTPUT_NAME curv)
target_link_libraries(curv_app PRIVATE curv_app_objects curv_warnings)
install(TARGETS curv_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
