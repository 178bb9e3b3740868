# ctest script: install the build tree into a temporary prefix; check that the installed headers
# are exactly the public ones (the include/ folders of libcurv/, segment/ and render/, nothing of
# their src/); configure and build a downstream project against the prefix with
# find_package(curv), which compiles every installed header on its own and links a program with
# curv::curv only; run it, and run the installed `curv` binary and Python package.
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "${v} not set")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${WORK_DIR}/build
                        -G Ninja -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "find_package(curv) from the installed prefix failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(rc)
  message(FATAL_ERROR "building the consumer (or an installed header alone) failed: ${rc}\n${out}")
endif()
# The installed headers are the public ones: the include/ trees of the libraries, no more, no less.
file(STRINGS ${WORK_DIR}/build/installed_headers.txt installed)
set(public "")
foreach(lib libcurv segment render)
  file(GLOB_RECURSE found RELATIVE ${SOURCE_DIR}/${lib}/include ${SOURCE_DIR}/${lib}/include/curv/*.h)
  list(APPEND public ${found})
endforeach()
list(SORT public)
if(NOT installed STREQUAL public)
  set(extra ${installed})
  list(REMOVE_ITEM extra ${public})
  set(missing ${public})
  list(REMOVE_ITEM missing ${installed})
  message(FATAL_ERROR "installed headers differ from the public ones; not public: ${extra}; "
                      "not installed: ${missing}")
endif()
file(GLOB_RECURSE not_headers ${prefix}/include/*)
list(FILTER not_headers EXCLUDE REGEX "\\.h$")
if(not_headers)
  message(FATAL_ERROR "installed files that are not headers: ${not_headers}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${prefix}/lib ${WORK_DIR}/build/consumer
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(rc)
  message(FATAL_ERROR "consumer failed: ${rc} ${out}")
endif()
message(STATUS "${out}")
# The installed command runs from its own prefix (RPATH), without LD_LIBRARY_PATH.
execute_process(COMMAND ${prefix}/bin/curv methods RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(rc OR NOT out MATCHES "rusinkiewicz")
  message(FATAL_ERROR "installed curv does not run: ${rc} ${out}")
endif()
# The library users' example builds on its own against the installed package too.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${WORK_DIR}/examples
                        -G Ninja -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc)
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/examples RESULT_VARIABLE rc OUTPUT_QUIET)
endif()
if(rc)
  message(FATAL_ERROR "building examples/ against the installed curv failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${prefix}/lib
                        ${WORK_DIR}/examples/estimate_sphere ${SOURCE_DIR}/examples/fandisk.off
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(rc OR NOT out MATCHES "fandisk.off: 6475 vertices")
  message(FATAL_ERROR "the installed example does not run: ${rc} ${out}")
endif()
# pkg-config: the consumer compiled and linked with only what `pkg-config --cflags --libs curv`
# gives (the installed curv.pc, found from the prefix; Eigen through its own eigen3.pc).
file(GLOB_RECURSE pc_files ${prefix}/curv.pc)
list(LENGTH pc_files n_pc)
if(NOT n_pc EQUAL 1)
  message(FATAL_ERROR "expected one installed curv.pc under ${prefix}, found: ${pc_files}")
endif()
get_filename_component(pc_dir ${pc_files} DIRECTORY)
find_program(PKG_CONFIG pkg-config REQUIRED)
find_program(CXX NAMES c++ g++ REQUIRED)
execute_process(COMMAND ${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${pc_dir} ${PKG_CONFIG} --cflags --libs curv
                RESULT_VARIABLE rc OUTPUT_VARIABLE pc_flags OUTPUT_STRIP_TRAILING_WHITESPACE)
if(rc)
  message(FATAL_ERROR "pkg-config --cflags --libs curv failed: ${rc}")
endif()
separate_arguments(pc_flags UNIX_COMMAND "${pc_flags}")
execute_process(COMMAND ${CXX} ${SOURCE_DIR}/tests/install/consumer/main.cpp ${pc_flags}
                        -o ${WORK_DIR}/consumer_pkg_config RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the consumer with pkg-config's flags (${pc_flags}) failed: ${rc}")
endif()
execute_process(COMMAND ${WORK_DIR}/consumer_pkg_config RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(rc OR NOT out MATCHES "consumer: 2000 vertices")
  message(FATAL_ERROR "the pkg-config consumer does not run: ${rc} ${out}")
endif()
message(STATUS "pkg-config consumer: ${out}")

# The installed Python package (when the build has it): imported from the prefix alone, with no
# LD_LIBRARY_PATH (its RPATH finds the installed libraries), it estimates a generated sphere.
if(DEFINED PYTHON AND NOT PYTHON STREQUAL "")
  file(GLOB_RECURSE py_init ${prefix}/__init__.py)
  list(FILTER py_init INCLUDE REGEX "/curv/__init__\\.py$")
  list(LENGTH py_init n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "expected one installed curv/__init__.py under ${prefix}, found: ${py_init}")
  endif()
  get_filename_component(py_pkg ${py_init} DIRECTORY)
  get_filename_component(py_dir ${py_pkg} DIRECTORY)
  foreach(f __init__.pyi py.typed)
    if(NOT EXISTS ${py_pkg}/${f})
      message(FATAL_ERROR "the installed Python package has no ${f}")
    endif()
  endforeach()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${py_dir} PYTHONDONTWRITEBYTECODE=1
                          ${PYTHON} -c
                          "import curv; g = curv.generate(surface='sphere', vertices=2000); c = curv.estimate(g.surface); assert curv.__file__.startswith('${py_dir}'), curv.__file__; assert abs(float(c.k1.mean()) - 1.0) < 0.01, c.k1.mean(); print('python', curv.__version__, c.k1.mean())"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the installed Python package does not work: ${rc} ${out} ${err}")
  endif()
  message(STATUS "installed Python package: ${out}")
endif()
