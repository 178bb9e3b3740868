# segment/: curvature-clustering mesh segmentation (Lavoué, Dupont & Baskurt 2005 style).
curv_add_library(curv_segment EXPORT_NAME segment)
target_link_libraries(curv_segment PUBLIC curv::curv PRIVATE curv_warnings OpenMP::OpenMP_CXX)
