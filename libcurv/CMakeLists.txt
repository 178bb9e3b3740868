# libcurv: curvature tensors, derivatives and normals on meshes and point clouds.
# Sources are listed by folder (core, io, surfaces, normals, neighborhoods, estimators).
file(GLOB_RECURSE CURV_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/curv/*.cpp)
file(GLOB_RECURSE CURV_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/curv/*.h)

add_library(curv SHARED ${CURV_SOURCES})
add_library(curv::curv ALIAS curv)
# The robust kernels' AVX-512 code may use EVEX fused multiply-adds (part of AVX-512F): products
# are not contracted into them, so every sample's arithmetic rounds as in the scalar loop.
set_source_files_properties(curv/estimators/robust_kernels.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
set_target_properties(curv PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                      EXPORT_NAME curv)
target_include_directories(curv PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(curv
  PUBLIC Eigen3::Eigen
  PRIVATE curv_warnings curv_openmesh nanoflann::nanoflann Qhull::qhull_r OpenMP::OpenMP_CXX)

install(TARGETS curv EXPORT curvTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(h ${CURV_HEADERS})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${h})
  get_filename_component(dir ${rel} DIRECTORY)
  install(FILES ${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir})
endforeach()
