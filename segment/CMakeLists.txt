# segment/: curvature-clustering mesh segmentation (Lavoué, Dupont & Baskurt 2005 style).
# Public headers in include/curv/segment/, sources and private headers in src/curv/segment/.
curv_add_library(curv_segment EXPORT_NAME segment
  PUBLIC curv::curv
  PRIVATE curv_warnings curv_detail_headers OpenMP::OpenMP_CXX)
