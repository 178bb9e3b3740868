#pragma once
//! \file
//! The Princeton Segmentation Benchmark's metrics (Chen, Golovinskiy & Funkhouser 2009,
//! "A Benchmark for 3D Mesh Segmentation") comparing a segmentation S1 with a reference S2, both
//! given per input face of the same mesh (the .seg order). Conventions, checked against values
//! computed with the benchmark's own formulas for pairs of its human segmentations of models 1
//! (Human), 321 (Mech) and 341 (Bearing) (docs/algorithms.md, section "Segmentation benchmark
//! metrics"):
//! - 1 - Rand Index, counted over faces: (sum_i a_i^2 + sum_j b_j^2 - 2 sum_ij n_ij^2) / (n - 1)^2
//!   with n_ij the faces labelled i in S1 and j in S2, a_i, b_j the segment sizes, n the face count
//!   (the benchmark's normalisation; it differs from 1 - RI over the n(n-1)/2 pairs by a factor
//!   n / (n - 1));
//! - Hamming distance, area-weighted (Huang & Dom 1995): Rm (missing rate) = sum over reference
//!   segments of the area outside the S1 segment that overlaps it most, over the total area; Rf
//!   (false alarm rate) the same with the roles swapped; HD = (Rm + Rf) / 2;
//! - consistency errors (Martin et al. 2001), area-weighted: with E(A, B, f) = |R(A, f) \ R(B, f)|
//! /
//!   |R(A, f)| (R(A, f) the segment of A holding face f, |.| area), GCE = min(sum_f w_f E(S1, S2,
//!   f), sum_f w_f E(S2, S1, f)) and LCE = sum_f w_f min(E(S1, S2, f), E(S2, S1, f)), w_f = area /
//!   total;
//! - cut discrepancy: for the cut edges of S1 (mesh edges between faces of different segments),
//!   the length-weighted mean over their endpoints of the distance along mesh edges (Dijkstra)
//!   to the nearest vertex on a cut of S2, and symmetrically; CD = (DCD(S1 -> S2) + DCD(S2 -> S1))
//!   / avgRadius, avgRadius = area-weighted mean distance of the faces' centroids from the
//!   surface's centroid. Undefined (NaN) when either segmentation has no cut. The 1 - RI and HD
//!   conventions match the benchmark's values to the printed digits; GCE, LCE and CD follow the
//!   paper's definitions and have no reference values here.
#include "curv/core/surface.h"
#include "curv/export.h"

#include <vector>

namespace curv::segment {

struct SegmentationScores {
  double rand_index_error = 0.0;             //!< 1 - RI (face counts)
  double hamming = 0.0;                      //!< HD = (Rm + Rf) / 2 (area)
  double missing_rate = 0.0;                 //!< Rm
  double false_alarm_rate = 0.0;             //!< Rf
  double gce = 0.0, lce = 0.0;               //!< consistency errors (area)
  double cut_discrepancy = 0.0;              //!< CD, NaN when undefined
  int segments = 0, reference_segments = 0;  //!< distinct labels in S1 and in S2
};

struct ScoreOptions {
  bool cut_discrepancy = true;  //!< the only metric that needs distances (a Dijkstra per pair)
};

//! Scores `labels` against `reference`, both one label per input face of `mesh` (mesh.face_source
//! maps triangles to input faces). Labels need not be compact.
//! \throw UsageError if a size differs from mesh.input_face_count (or the triangle count when the
//! mesh has no face_source) or a label is negative; InputError if the mesh has no area.
CURV_API SegmentationScores score_segmentation(const Surface& mesh, const std::vector<int>& labels,
                                               const std::vector<int>& reference,
                                               const ScoreOptions& options = {});

//! The mean of each score over several references (CD over those where it is defined; NaN if
//! none). `segments` is S1's; `reference_segments` the mean rounded.
CURV_API SegmentationScores mean_scores(const std::vector<SegmentationScores>& scores);

}  // namespace curv::segment
