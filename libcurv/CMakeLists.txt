# libcurv: curvature tensors, derivatives and normals on meshes and point clouds.
# Public headers in include/curv/<folder>/ (core, io, surfaces, normals, neighborhoods, estimators,
# eval), installed; sources and private headers in src/curv/<folder>/, never installed
# (curv_add_library, cmake/CurvLibrary.cmake).
curv_add_library(curv EXPORT_NAME curv
  PUBLIC Eigen3::Eigen
  PRIVATE curv_warnings nanoflann::nanoflann Qhull::qhull_r OpenMP::OpenMP_CXX)
# The robust kernels' AVX-512 code may use EVEX fused multiply-adds (part of AVX-512F): products
# are not contracted into them, so every sample's arithmetic rounds as in the scalar loop.
set_source_files_properties(src/curv/estimators/robust_kernels.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# libcurv's header-only private helpers (src/curv/core/: splitmix64.h, union_find.h,
# huge_page_hint.h) for the project's code built beside it that links only the shared library:
# segment/ (the k-means++ draws, the feature lines) and apps/process_memory/ (the huge-page
# hint). Never installed or exported; a private header with out-of-line code needs curv_objects.
add_library(curv_detail_headers INTERFACE)
target_include_directories(curv_detail_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
