# report/: the estimators compared as a report (`curv compare -o DIR`): contact sheets drawn with
# render/, segmentations from segment/, the tables of libcurv's comparison, report.json and
# index.html. It composes the two libraries, so it sits above them, beside apps/.
# A static library, not installed: the `curv` command and tests/report link it; it is a page the
# command writes, not an interface for other programs.
file(GLOB_RECURSE CURV_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/curv/*.cpp)
add_library(curv_report STATIC ${CURV_REPORT_SOURCES})
add_library(curv::report ALIAS curv_report)
target_include_directories(curv_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(curv_report PUBLIC curv::curv
  PRIVATE curv::render curv::segment curv_warnings nlohmann_json::nlohmann_json)
