# render/: headless OSMesa line-drawing renderer (suggestive contours, DeCarlo et al. 2003).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO>=2.4)
find_package(glm 0.9.9 REQUIRED CONFIG)

# Public headers in include/curv/render/; sources and private headers (gl.h: OSMesa and OpenGL)
# in src/curv/render/.
curv_add_library(curv_render EXPORT_NAME render
  PUBLIC curv::curv
  PRIVATE curv_warnings PkgConfig::OSMESA glm::glm OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
set_target_properties(curv_render PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(curv_render_objects PRIVATE GL_GLEXT_PROTOTYPES)

# PNG through OpenImageIO, as a plugin that libcurv_render dlopens from its own directory on
# first use: linking OpenImageIO directly would load its ~260 dependent libraries (~0.5 s of CPU)
# at the start of every program using the library, every `curv` subcommand included.
add_library(curv_render_oiio MODULE ${CMAKE_CURRENT_SOURCE_DIR}/plugin/oiio_png.cpp)
set_target_properties(curv_render_oiio PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(curv_render_oiio PRIVATE curv_warnings PkgConfig::OIIO)
add_dependencies(curv_render curv_render_oiio)
install(TARGETS curv_render_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
