# libcurv: curvature tensors, derivatives and normals on meshes and point clouds.
# Sources by folder (core, io, surfaces, normals, neighborhoods, estimators), globbed and their
# headers installed by curv_add_library (cmake/CurvLibrary.cmake).
curv_add_library(curv EXPORT_NAME curv)
# The robust kernels' AVX-512 code may use EVEX fused multiply-adds (part of AVX-512F): products
# are not contracted into them, so every sample's arithmetic rounds as in the scalar loop.
set_source_files_properties(curv/estimators/robust_kernels.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(curv
  PUBLIC Eigen3::Eigen
  PRIVATE curv_warnings nanoflann::nanoflann Qhull::qhull_r OpenMP::OpenMP_CXX)
