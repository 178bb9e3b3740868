# The Python package `curv`: the pybind11 module curv._curv (module.cpp) with the pure-Python
# layer (curv/__init__.py) and type stubs written from the option tables (stubgen.cpp), laid out
# in <build>/python/curv so that PYTHONPATH=<build>/python imports it; `cmake --install` puts the
# same folder in CURV_PYTHON_INSTALL_DIR.
# Debian's interpreter, whose numpy, pytest and matplotlib the package list installs, before any
# other python3 a PATH finds first (pyenv, a virtualenv).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)
set(CURV_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "The interpreter the tests run")

set(_pkg ${PROJECT_BINARY_DIR}/python/curv)
# NO_EXTRAS: no link-time optimisation (minutes of build for nothing measurable here).
pybind11_add_module(curv_python MODULE NO_EXTRAS module.cpp)
set_target_properties(curv_python PROPERTIES OUTPUT_NAME _curv LIBRARY_OUTPUT_DIRECTORY ${_pkg})
target_link_libraries(curv_python PRIVATE curv_frontend curv_warnings)
target_compile_definitions(curv_python PRIVATE CURV_VERSION="${PROJECT_VERSION}")

add_executable(curv_stubgen stubgen.cpp)
target_link_libraries(curv_stubgen PRIVATE curv_frontend curv_warnings)

set(_src ${CMAKE_CURRENT_SOURCE_DIR}/curv)
add_custom_command(OUTPUT ${_pkg}/__init__.py ${_pkg}/batch.py ${_pkg}/py.typed
                   COMMAND ${CMAKE_COMMAND} -E copy ${_src}/__init__.py ${_pkg}/__init__.py
                   COMMAND ${CMAKE_COMMAND} -E copy ${_src}/batch.py ${_pkg}/batch.py
                   COMMAND ${CMAKE_COMMAND} -E touch ${_pkg}/py.typed
                   DEPENDS ${_src}/__init__.py ${_src}/batch.py
                   COMMENT "curv Python package")
add_custom_command(OUTPUT ${_pkg}/__init__.pyi
                   COMMAND curv_stubgen ${_src}/__init__.pyi.in ${_pkg}/__init__.pyi
                   DEPENDS curv_stubgen ${_src}/__init__.pyi.in
                   COMMENT "curv Python type stubs")
add_custom_target(curv_python_package ALL
                  DEPENDS ${_pkg}/__init__.py ${_pkg}/batch.py ${_pkg}/py.typed ${_pkg}/__init__.pyi curv_python)

# Installed where Debian's python3 looks for packages under the prefix (/usr/local by default).
set(CURV_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE PATH "Where `cmake --install` puts the curv Python package (relative to the prefix)")
file(RELATIVE_PATH _to_lib /prefix/${CURV_PYTHON_INSTALL_DIR}/curv /prefix/${CMAKE_INSTALL_LIBDIR})
set_target_properties(curv_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_to_lib}")
install(TARGETS curv_python LIBRARY DESTINATION ${CURV_PYTHON_INSTALL_DIR}/curv)
install(FILES ${_pkg}/__init__.py ${_pkg}/batch.py ${_pkg}/py.typed ${_pkg}/__init__.pyi
        DESTINATION ${CURV_PYTHON_INSTALL_DIR}/curv)
