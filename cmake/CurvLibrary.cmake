# curv_add_library(<target> EXPORT_NAME <name> [PUBLIC <libs>...] [PRIVATE <libs>...])
#
# One installed shared library of the project (libcurv/, segment/, render/), laid out as
#   include/curv/...  its public headers: installed under include/ with their folders; the only
#                     include directory of the installed target;
#   src/curv/...      its sources and, beside them, its private headers: never installed.
# The sources (every src/curv/*.cpp) are compiled once, into the OBJECT library <target>_objects
# (position-independent, hidden symbol visibility: the shared library exports only what the public
# headers mark CURV_API, see include/curv/export.h). The shared library <target> is linked from
# those object files; it is aliased curv::<name>, versioned with the project and exported in
# curvTargets as curv::<name>.
#
# Code of the project that may use a library's internals (the tests of private code, curv_bench)
# links <target>_objects instead of <target>: the same object files, every symbol, and src/ on
# its include path. Such a program links no shared copy of the same library (not <target>, nor a
# library built on it), or the library's code would be in the process twice.
#
# PUBLIC libraries are usage requirements of both targets (the shared library's consumers need
# them); PRIVATE ones are the objects' (their link part reaches whatever links the objects, the
# shared library included). The caller adds further compile options and definitions to
# <target>_objects, and output properties to <target>.
function(curv_add_library target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "EXPORT_NAME" "PUBLIC;PRIVATE")
  if(NOT arg_EXPORT_NAME)
    message(FATAL_ERROR "curv_add_library(${target}): EXPORT_NAME is required")
  endif()
  set(dir ${CMAKE_CURRENT_SOURCE_DIR})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${dir}/src/curv/*.cpp)

  add_library(${target}_objects OBJECT ${sources})
  set_target_properties(${target}_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                     CXX_VISIBILITY_PRESET hidden
                                                     VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(${target}_objects PUBLIC ${dir}/include ${dir}/src)
  target_link_libraries(${target}_objects PUBLIC ${arg_PUBLIC} PRIVATE ${arg_PRIVATE})

  add_library(${target} SHARED)
  add_library(curv::${arg_EXPORT_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES VERSION ${PROJECT_VERSION}
                                             SOVERSION ${PROJECT_VERSION_MAJOR}
                                             EXPORT_NAME ${arg_EXPORT_NAME})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${dir}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${arg_PUBLIC} PRIVATE ${target}_objects)
  # The public headers use C++20 (std::span, designated initialisers): consumers get it with the
  # target, exported.
  target_compile_features(${target} PUBLIC cxx_std_20)

  install(TARGETS ${target} EXPORT curvTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.h")
endfunction()
