# segment/: curvature-clustering mesh segmentation (Lavoué, Dupont & Baskurt 2005 style).
file(GLOB_RECURSE CURV_SEGMENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/curv/*.cpp)
file(GLOB_RECURSE CURV_SEGMENT_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/curv/*.h)
add_library(curv_segment SHARED ${CURV_SEGMENT_SOURCES})
add_library(curv::segment ALIAS curv_segment)
set_target_properties(curv_segment PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                              EXPORT_NAME segment)
target_include_directories(curv_segment PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(curv_segment PUBLIC curv::curv PRIVATE curv_warnings OpenMP::OpenMP_CXX)
install(TARGETS curv_segment EXPORT curvTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(h ${CURV_SEGMENT_HEADERS})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${h})
  get_filename_component(dir ${rel} DIRECTORY)
  install(FILES ${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir})
endforeach()
