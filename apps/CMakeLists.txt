# The `curv` command: one executable, one source file per subcommand, with the process's memory
# policy (process_memory/).
add_subdirectory(process_memory)
file(GLOB CURV_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(curv_app ${CURV_APP_SOURCES})
set_target_properties(curv_app PROPERTIES OUTPUT_NAME curv)
target_link_libraries(curv_app PRIVATE curv::curv curv::segment curv::render curv::report
                      curv_frontend curv_process_memory curv_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS curv_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
