find_package(GTest REQUIRED)
include(GoogleTest)

set(CURV_TEST_EXTRA_LIBS_io curv_openmesh curv::segment)  # io: OpenMesh as an oracle for the readers; segment for the .seg reader
set(CURV_TEST_EXTRA_LIBS_render curv::render)  # render: the line-drawing library
set(CURV_TEST_EXTRA_LIBS_segment curv::segment)  # segment: the segmentation library
set(CURV_TEST_EXTRA_LIBS_report curv::report curv::render curv::segment)  # report: the report library; colour maps, sheets, PNG reading; segmentations
set(CURV_TEST_EXTRA_LIBS_apps curv_app_objects)  # apps: the command's own code (its command line)
# The libcurv of each test executable: the shared library curv::curv, whose exported API is all
# most suites use (so they also check that it is exported), or for the suites of private code
# curv_objects, libcurv's object files (every symbol, and the private headers of libcurv/src/):
# estimators (the robust kernels, region and wide step), surfaces (the random streams). A suite
# on curv_objects links no library built on the shared libcurv (segment, render, report).
set(CURV_TEST_LIBCURV_estimators curv_objects)
set(CURV_TEST_LIBCURV_surfaces curv_objects)

# Shared helpers for all test executables (paths to data and to the curv binary).
add_library(curv_test_support STATIC support/test_support.cpp)
target_include_directories(curv_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(curv_test_support PUBLIC GTest::gtest curv_warnings)
target_compile_definitions(curv_test_support PUBLIC
  CURV_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  CURV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  CURV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CURV_EXE="$<TARGET_FILE:curv_app>")

# One test executable per folder of tests/ (core, io, surfaces, estimators, cli, ...).
file(GLOB _test_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${_test_dirs})
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir} OR dir STREQUAL "data" OR dir STREQUAL "support")
    continue()
  endif()
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT _srcs)
    continue()
  endif()
  set(exe curv_${dir}_tests)
  set(_libcurv curv::curv)
  if(DEFINED CURV_TEST_LIBCURV_${dir})
    set(_libcurv ${CURV_TEST_LIBCURV_${dir}})
    if(DEFINED CURV_TEST_EXTRA_LIBS_${dir})
      message(FATAL_ERROR "tests/${dir} links ${_libcurv}: it cannot also link the shared "
                          "libraries ${CURV_TEST_EXTRA_LIBS_${dir}}")
    endif()
  endif()
  add_executable(${exe} ${_srcs})
  target_link_libraries(${exe} PRIVATE ${_libcurv} curv_test_support GTest::gtest_main curv_warnings
                        ${CURV_TEST_EXTRA_LIBS_${dir}})
  # Several suites run the real `curv` binary: build it before any test executable.
  add_dependencies(${exe} curv_app)
  gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# The installed package: find_package(curv) from another project, and the installed binary.
add_test(NAME install_and_find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-check -DPYTHON=${CURV_PYTHON_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)
set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 600)

# The Python package: pytest (tests/python) on the module in <build>/python, against analytic truth
# and the curv binary's outputs.
if(TARGET curv_python)
  add_test(NAME python_tests
           COMMAND ${CURV_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CURV_EXE=$<TARGET_FILE:curv_app>;CURV_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 600)
endif()

# The house style: every C++ file formatted as .clang-format says (skipped without clang-format).
add_test(NAME format_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(format_check PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
