# curv_add_library(<target> EXPORT_NAME <name>)
#
# One installed shared library of the project (libcurv/, segment/, render/): its sources are every
# curv/*.cpp below the calling folder, and every curv/*.h there is installed under include/ with
# its folder. The target is aliased curv::<name>, versioned with the project, exported in
# curvTargets as curv::<name>, and includes its folder (the build tree) or include/ (installed).
# The caller adds its compile options, definitions and links.
function(curv_add_library target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "EXPORT_NAME" "")
  if(NOT arg_EXPORT_NAME)
    message(FATAL_ERROR "curv_add_library(${target}): EXPORT_NAME is required")
  endif()
  set(dir ${CMAKE_CURRENT_SOURCE_DIR})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${dir}/curv/*.cpp)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS ${dir}/curv/*.h)
  add_library(${target} SHARED ${sources})
  add_library(curv::${arg_EXPORT_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES VERSION ${PROJECT_VERSION}
                                             SOVERSION ${PROJECT_VERSION_MAJOR}
                                             EXPORT_NAME ${arg_EXPORT_NAME})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${dir}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS ${target} EXPORT curvTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  foreach(h ${headers})
    file(RELATIVE_PATH rel ${dir} ${h})
    get_filename_component(hdir ${rel} DIRECTORY)
    install(FILES ${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${hdir})
  endforeach()
endfunction()
