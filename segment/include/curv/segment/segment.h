#pragma once
//! \file
//! Curvature-clustering mesh segmentation in the spirit of Lavoue, Dupont & Baskurt (2005),
//! "A new CAD mesh segmentation method, based on curvature tensor analysis", as reconstructed in
//! docs/algorithms.md, section "Segmentation" (the paper's text was not available). Pipeline:
//!  1. sharp edges (dihedral angle confirmed by wing normals, boundary, non-manifold; see
//!     sharp_edges.h) separate regions; vertices on them, and the rings around them whose
//!     curvature the estimator smeared (`sharp_exclusion_rings`), are not clustered;
//!  2. per-vertex descriptor (tanh(k1 L / s), tanh(k2 L / s)) with L = sqrt(total area) and s =
//!     `curvature_scale`: scale-free, a soft clamp of extreme values, and a fillet reads as one
//!     type whatever its radius; deterministic weighted K-means (k-means++ seeds, vertex areas);
//!  3. each triangle takes the cluster nearest to the mean descriptor of its reliable vertices;
//!     an opening of these labels (triangles next to another cluster set aside) breaks thin
//!     bridges; connected components of the rest, never across a sharp edge, are the regions,
//!     and the set-aside triangles (and those without a descriptor) grow back into them, longest
//!     shared edge first;
//!  4. greedy merging on the region adjacency graph, cheapest pair first, with a piecewise-
//!     constant Mumford-Shah cost  a_A a_B / (a_A + a_B) (|mu_A - mu_B|^2 + e) / (l_AB L)  (areas
//!     a, mean descriptors mu, common border length l): it grows with the curvature difference,
//!     shrinks with the length of the common border and is smallest for tiny regions; sharp parts
//!     of the border multiply it, concave ones more than convex ones (a threshold never merges
//!     across a border that is mostly sharp; a region count R does, as late as the cost says);
//!     down to R regions, or while the cost is below a threshold;
//!  5. border relaxation: each triangle on a non-sharp border takes the side whose curvature
//!     plateau (unsaturated (k1 L, k2 L), robust percentiles facing the border) is nearer to its
//!     most decided vertex, which puts borders where the estimate crosses halfway between the
//!     plateaus; pieces a region falls into become regions and are merged again as in 4;
//!  6. boundary rectification along principal directions (rectify.h);
//!  7. per input polygon, the area-weighted majority label; fragments of a region that are not
//!     edge-connected to its largest part join the neighbour they share the longest border with.
//! Deterministic: the same input, options and seed give bitwise the same labels for any thread
//! count; labels do not depend on the vertex order (given the same curvature values) and are
//! numbered 0..n-1 in order of first appearance in the input face order.
#include "curv/core/curvature.h"
#include "curv/core/parallel.h"
#include "curv/core/surface.h"
#include "curv/core/topology.h"
#include "curv/export.h"
#include "curv/segment/rectify.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace curv::segment {

struct SegmentOptions {
  int clusters = 6;  //!< K of the K-means (the paper's K); fewer are used if the data has fewer
                     //!< distinct values
  //! R: merge down to this many regions. 0: merge while the cost is below `merge_threshold`.
  int regions = 0;
  //! Merging stops when the cheapest pair costs at least this (used when regions == 0).
  //! Dimensionless: a strip of width w along a border of descriptor jump D survives when
  //! w D^2 > threshold x L, so the default keeps regions wider than ~1% of L at full contrast.
  double merge_threshold = 0.01;
  //! e in the merge cost a_A a_B / (a_A + a_B) (|mu_A - mu_B|^2 + e) / (l_AB L): even two regions
  //! of the same curvature pay for a short common border, so regions that only touch at a junction
  //! (two fillets meeting at a corner) stay apart while a region split along a long border merges.
  double merge_shape_weight = 0.1;
  //! The merge cost of two regions is multiplied by 1 + this x (sharp fraction of their common
  //! border). With a threshold, borders more than half sharp are never merged across.
  double sharp_merge_penalty = 100.0;
  //! Convex sharp edges count this much of a concave one in the penalty (parts meet at concave
  //! creases; convex creases are mostly edges within a part). Chosen on models 321 (Mech) and 341
  //! (Bearing) of the Princeton Segmentation Benchmark (1 - RI 0.18 -> 0.07 and 0.045 -> 0.028
  //! with robust curvature, from 1.0), so scores on those models are not held out.
  double convex_sharp_weight = 0.1;
  //! Interior edges whose face normals differ by more than this many degrees are sharp.
  double sharp_angle = 30.0;
  //! Sharp feature lines with fewer edges are dropped as noise. See SharpEdgeOptions.
  int min_sharp_line_edges = 4;
  //! Vertices up to this many rings from a sharp edge are not clustered either (estimators smear
  //! a crease over their support). -1: automatic, from how the 90th percentile of |descriptor|
  //! over the vertices d rings away decays with d (the rings before its excess over the far field
  //! halves; 0 when it does not decay within six rings, as along genuine fillets); up to twice as
  //! far plus one ring, vertices still above that halfway level are left out too (where creases
  //! meet, a support sees two of them). Vertices on sharp edges are never clustered.
  int sharp_exclusion_rings = -1;
  //! s of the descriptor tanh(k L / s): |k| L well above s saturates (a fillet whatever its radius,
  //! one type); |k| L well below s reads as flat.
  double curvature_scale = 5.0;
  //! Opening of the cluster labels before regions are formed: triangles next to another cluster
  //! are set aside and grow back into the regions, which breaks thin bridges and strips.
  bool open_labels = true;
  //! Sweeps of border relaxation (each moves a border by one triangle at most); 0 disables. Eight
  //! cover the wide blur of the robust estimator (three rings each side) on the test shapes.
  int relax_iterations = 8;
  bool rectify = true;  //!< boundary rectification along principal directions (step 6)
  RectifyOptions rectification;
  int kmeans_iterations = 100;
  std::uint64_t seed = 1;  //!< seeds the k-means++ draws
  int threads = 0;         //!< 0: all cores; results never depend on it
  ProgressFn progress;     //!< optional, fraction of work done
};

//! One region of the result.
struct RegionInfo {
  int triangles = 0;    //!< triangles of the (triangulated) surface
  int input_faces = 0;  //!< polygons of the input
  double area = 0.0;
  //! Area-weighted means over the region's triangles of the mean curvature of their vertices (the
  //! vertices off sharp edges when there are any), in the input's units.
  double mean_k1 = 0.0, mean_k2 = 0.0;
  Eigen::Vector2d mean_descriptor = Eigen::Vector2d::Zero();  //!< area-weighted, descriptor units
  int cluster = -1;  //!< K-means cluster covering most of its area (-1: no clustered vertex)
};

struct SegmentTimings {
  double sharp_edges = 0, clustering = 0, regions = 0, merging = 0, relaxation = 0,
         rectification = 0,
         total = 0;  //!< seconds
};

struct Segmentation {
  std::vector<int> face_label;        //!< per triangle of the Surface, 0..n-1
  std::vector<int> input_face_label;  //!< per input polygon (the .seg file), 0..n-1
  std::vector<RegionInfo> regions;    //!< n regions, indexed by label; each one edge-connected
  std::vector<Eigen::Vector2d> cluster_centers;  //!< K-means centres, descriptor units
  std::vector<int> vertex_cluster;  //!< per vertex, -1 where not clustered (sharp, no estimate)
  std::vector<unsigned char> sharp_edge;  //!< per MeshTopology edge
  double length_scale = 0.0;              //!< L = sqrt(total area)
  int sharp_exclusion_rings = 0;  //!< rings around sharp edges left out (chosen, or as asked)
  int initial_regions = 0;        //!< connected regions before merging
  int merges = 0;                 //!< merges done
  int sharp_merges = 0;           //!< of which across mostly-sharp borders (only to reach R)
  int relaxed_faces = 0;          //!< triangle moves made by relaxation
  int rectified_faces = 0;        //!< triangle moves made by rectification
  SegmentTimings timings;

  int num_regions() const { return static_cast<int>(regions.size()); }
};

//! The descriptor of one vertex: (tanh(k1 L / s), tanh(k2 L / s)).
CURV_API Eigen::Vector2d curvature_descriptor(double k1, double k2, double length_scale,
                                              double curvature_scale);

//! Segments a triangle mesh given its per-vertex curvature (any estimator of the suite).
//! `topology`: the mesh's when the caller has it (the one its estimate used), so it is not built
//! again; null (the default) builds it here.
//! \throw UsageError if `mesh` is not a mesh, the field's size differs from the vertex count, the
//! topology is another mesh's, or an option is out of range (clusters < 1, regions < 0, negative
//! or non-finite threshold, angle or scale). \throw InputError if the mesh has no face of
//! positive area.
CURV_API Segmentation segment_mesh(const Surface& mesh, const CurvatureField& curvature,
                                   const SegmentOptions& options = {},
                                   const MeshTopology* topology = nullptr);

}  // namespace curv::segment
