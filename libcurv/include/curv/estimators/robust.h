#pragma once
//! \file
//! Robust statistical estimation of curvature (Kalogerakis, Simari, Nowrouzezahrai & Singh,
//! SGP 2007): per point, a Geman-McLure M-estimation (IRLS) of the symmetric shape operator S from
//! normal variation samples S [dp.u, dp.v] = [dn.u, dn.v] taken over a fixed operating region, so
//! that the support adapts (shrinks on clean data, widens under noise, avoids feature edges).
//! Also the curvature derivative tensor fitted with the final weights (paper section 2.1) and the
//! re-estimation of normals from the final weights (section 3). Meshes and point clouds.
//!
//! The algorithm, per point c with unit normal n_c and tangent frame (u, v) (see
//! docs/algorithms.md, section "The robust estimator", for the project's decisions):
//! 1. Operating region: the points within geodesic distance rho = region_scale x (mean Euclidean
//!    distance from c to its 6 nearest other points); meshes: Dijkstra along edges (centre
//!    included), clouds: Euclidean radius. The one-ring (clouds: the 6 nearest neighbours) is
//!    always part of the region, also where an edge is longer than rho (a departure that only
//!    matters on badly shaped meshes; it keeps the initial guess defined). Where fewer than
//!    `min_region_points` points survive the pruning (step 2), rho grows by steps of 1.25x up to
//!    `max_region_growth` x: the 6-NN spacing adapts to the local density, but a cluster of
//!    near-duplicate vertices (a scan's or a CAD export's) makes it so small that the region holds
//!    3-5 points, whose fit has no redundancy.
//! 2. Pruning: a point p != c is dropped (with every sample containing it) if n_p . n_c < 0 or, on
//!    meshes, one of its incident face normals has a negative dot product with n_c.
//! 3. Samples: every pair of region points (`all_pairs`) or the mesh edges with both ends in the
//!    region (`edges`). Prior weight 2 / (d1^2 + d2^2) with d the distances of the two points from
//!    c.
//! 4. Initial guess: meshes: the one-ring edge samples (c, q) weighted by the mean of c's mixed
//!    Voronoi areas (Meyer et al. 2002) in the two triangles of the edge; clouds: the samples
//!    (c, p), p among the 6 nearest neighbours, equally weighted. If that system is singular the
//!    prior-weighted fit of all samples is used instead.
//! 5. IRLS: residual r = |S dp - dn| (2-vector in (u, v)); sigma = 1.4826 median r over all
//!    samples, never below the initial guess's sigma; weight = prior x 2 / (1 + (r / sigma)^2)^2,
//!    and 0 for samples other than the one-ring ones (clouds: (c, 6-NN)) whose previous residual
//!    exceeds leverage_cutoff x sigma. Weighted least squares on the 3x3 normal equations (ridge
//!    1e-12 x trace). Cost = sum prior x r^2 / (sigma^2 + r^2). A step is kept when it does not
//!    raise the cost at the scale its weights were made with (costs at different scales are not
//!    comparable), otherwise the previous tensor stays and the IRLS ends; then sigma is
//!    re-estimated. It stops when the step's relative decrease is below `tolerance`, or at
//!    `max_iterations`.
//! 6. Output: k1 >= k2 and d1, d2 from S (curvature.h conventions).
//! 7. Status and confidence: the standard errors of k1 and k2 (CurvatureField::standard_error)
//!    from the final weighted fit: covariance s^2 A^-1 of (e, f, g) with A the final normal
//!    equations and s^2 = sum w r^2 / (2 n - 3) over the n samples of non-zero weight, inflated
//!    by n / (m - 1) for the m points they use (pairs share their points' noise), then
//!    first-order perturbation of the eigenvalues. `ok` means: the IRLS converged, at least
//!    `min_fit_points` points carry weight (else `too_few_samples`), and the larger standard
//!    error is at most `max_standard_error` / spacing (else `ill_conditioned`: samples of one
//!    direction, or too few for their spread). The standard error holds the noise and the linear
//!    model's misfit seen in the residuals; it does not hold the error the samples share (normal
//!    errors correlated over the region, bias): measured errors are 3-6 standard errors RMS
//!    (docs/results.md). Use it to rank and flag vertices, not as a calibrated interval.
//!
//! Defaults and departures from the paper (RobustOptions::paper() gives the paper's settings):
//! the defaults re-estimate the normals twice (section 3) before the final fit, weight the
//! neighbours of that re-estimation by their mean Geman-McLure weight, correct its second-order
//! transport bias, add a constant term to the 1 / d^2 prior, grow regions left with too few
//! points, test that a fit is determined (step 7), and start on meshes from area-weighted
//! normals (`mesh_normals`): Max (1999) normals beside near-duplicate vertices are random under
//! noise, and the vertices of a 4-point region around them got k ~ 10^3 with status ok.
//! After each re-estimation pass the defaults also re-estimate every normal once more over a wider
//! ball chosen from that pass's fit (the wide step, `wide_region_scale`, robust_wide.h): a region
//! of a fixed number of spacings sees normal noise of a fixed angle under noise proportional to
//! the edge length, so its curvature error grows with resolution; a ball fixed relative to the
//! surface (radii of curvature, noise over curvature, at most 24 spacings) averages ever more
//! normals, and the ball stops where the surface bends (creases keep their edges). It is what
//! makes the error fall with resolution on irregular meshes with 2% noise; on the regular torus of
//! Fig. 10a most balls stay below 1.5 region radii, where the pass's normal is kept, and no row
//! changes by 1%.
//! `adapt_refinement_region()` (`--region-scale auto`, no wide step) instead lets the
//! re-estimation passes choose each vertex's region; it is about as accurate on the irregular
//! meshes, costs 2-3x the time and loses on the
//! regular torus at noise 1.0 (docs/results.md). Measured reasons for the older departures
//! (regular torus of 10K vertices, irregular torus and helicoid with 2% noise, Max (1999) input
//! normals; the larger of the RMS errors of k1 and k2 over interior vertices):
//! - With the paper's settings the input normals dominate the error on irregular meshes: Max
//!   normals on short edges are off by 20-60 degrees (even flipped on folded slivers), a centre
//!   with such a normal cannot be fitted in its own frame, and the paper's sample weight of (p, c)
//!   in the normal re-estimation favours neighbours sharing the centre's error (its residual
//!   involves n_c). Irregular torus 8K: 0.37 (paper) -> 0.028 (defaults); 32K: 0.59 -> 0.029;
//!   irregular helicoid 8K: 0.64 -> 0.066; 32K: 4.95 -> 0.12 (Rusinkiewicz:
//!   0.45, 1.21, 1.62, 4.13).
//! - The pure 1 / d^2 prior gives a sample (c, q) with q at 1% of an edge from c a weight 10^4
//!   times a typical one: with the bounded Geman-McLure cost a single such sample (with noisy
//!   normals) captures the fit. The constant term (the variance model's intercept) caps it.
//! - Each linear re-estimation pass leaves a bias of order |grad S| rho^2 (0.15 degrees per pass
//!   on the clean torus, RMS 0.0025 after one pass instead of 0.001): the `corrected` model
//!   removes it where it is significant and leaves noisy estimates unchanged.
//! - Noise on the regular torus (p = 0.05 / 0.1 / 0.2 of the median edge): paper 0.025 / 0.053 /
//!   0.124, defaults 0.007 / 0.010 / 0.025 (Rusinkiewicz 0.13 / 0.27 / 0.56); clean: paper 0.0010,
//!   defaults 0.0014 (Rusinkiewicz 0.0006). The price: three estimation passes instead of one.
//! Cost (docs/performance.md): with the defaults about 51 us of CPU per vertex on the project's
//! machine (three passes of ~10 IRLS iterations over ~400 samples, and the wide step, about 4-5 us
//! per point in a pass whose balls are wide: 9% of the 1M-torus profile), ~25 us with edge
//! sampling; linear in the number of points; results independent of the thread count and of the
//! vector width of the kernels. Known limitation: a vertex whose one-ring reaches a crease
//! (cylinder-cone, Fig. 7) has a contaminated initial guess and more than half of its pair samples
//! involve crease or far-side points (Max normals on the crease blend both sides): the
//! M-estimator's breakdown point is exceeded and the estimate is wrong there (k1 ~ 3 instead of 1
//! on the cylinder side); one row further away the cross-crease samples are rejected as the paper
//! shows.
#include "curv/core/curvature.h"
#include "curv/core/topology.h"
#include "curv/estimators/run.h"
#include "curv/export.h"
#include "curv/normals/normals.h"

#include <cstdint>
#include <limits>
#include <string_view>
#include <utility>
#include <vector>

namespace curv {

//! Which pairs of region points give normal variation samples.
enum class RobustSampling : std::uint8_t {
  all_pairs,  //!< every pair of region points (the paper's dense mode; method `robust`)
  edges,      //!< only mesh edges inside the region (method `robust-edge`; meshes only)
};

//! How a sample's residual is measured.
enum class ResidualScaling : std::uint8_t {
  none,    //!< |S dp - dn|, a normal difference (the paper)
  length,  //!< |S dp - dn| / |dp|, a curvature difference: short samples no longer look like
           //!< inliers whatever their normals; the least squares then weight each sample by
           //!< 1 / |dp|^2 on top of its prior and M-estimation weight
};

//! Which weight w_pc a neighbour p gets in the section 3 normal re-estimation of c.
enum class RobustNormalWeight : std::uint8_t {
  sample,  //!< the final weight of the sample (p, c), else the mean final weight of the samples
           //!< containing p (the paper / algorithms.md)
  point,   //!< always the mean final weight of the samples containing p
  point_robust,  //!< the mean final M-estimation (Geman-McLure) weight of the samples
                 //!< containing p, without the distance prior
};

//! The model of the normal field fitted for the section 3 re-estimation.
enum class RobustNormalModel : std::uint8_t {
  linear,     //!< equation (4): dn = M dp, M 3x2 (the paper)
  corrected,  //!< equation (4), plus the second-order term of the normal field that the linear
              //!< transport leaves (a bias of order |grad S| rho^2): estimated by a weighted
              //!< quadratic regression of the transported normals on position and shrunk by
              //!< its own noise (positive-part James-Stein), so it fades out under noise
};

//! "all-pairs", "edges"; "none", "length"; "sample", "point", "point-robust"; "linear",
//! "corrected". \throw UsageError on an unknown name.
CURV_API RobustSampling parse_robust_sampling(std::string_view name);
CURV_API ResidualScaling parse_residual_scaling(std::string_view name);
CURV_API RobustNormalWeight parse_robust_normal_weight(std::string_view name);
CURV_API RobustNormalModel parse_robust_normal_model(std::string_view name);
CURV_API std::string_view name_of(RobustSampling s);
CURV_API std::string_view name_of(ResidualScaling s);
CURV_API std::string_view name_of(RobustNormalWeight w);
CURV_API std::string_view name_of(RobustNormalModel m);

struct RobustOptions {
  //! Sample pairs: all pairs of the region (paper's dense mode) or mesh edges only.
  RobustSampling sampling = RobustSampling::all_pairs;
  //! Operating radius = region_scale x mean distance to the 6 nearest other points (paper: 3).
  //! Must be > 0.
  double region_scale = 3.0;
  //! region_scale of the normal re-estimation passes (refine_normals); 0: region_scale. With
  //! refine_curvature_radius or refine_noise_radius, the largest radius they may choose. >= 0.
  double refine_region_scale = 0.0;
  //! A re-estimation region wider than region_scale spacings samples its mesh edges only instead
  //! of all pairs (meshes; clouds keep all pairs).
  bool refine_edges = false;
  //! Where > 0 (and refine_region_scale > 0), the re-estimation passes after the first bound each
  //! vertex's radius by this many radii of curvature of its previous fit (alpha / max |k|), within
  //! [region_scale, refine_region_scale] spacings. >= 0.
  double refine_curvature_radius = 0.0;
  //! Likewise, by this many sigma / max |k| of the previous fit (sigma its final scale). >= 0.
  double refine_noise_radius = 0.0;
  //! The wide normal step after each re-estimation pass (robust_wide.h: a weighted quadratic
  //! regression of the pass's normals over a ball chosen from each point's fit): the ball's radius
  //! is at most wide_region_scale spacings, wide_curvature_radius radii of curvature (alpha /
  //! max |k|) and wide_noise_radius sigma / max |k| (sigma the fit's final scale), and it applies
  //! only where that radius exceeds 1.5 x region_scale spacings (in full from 3x). It is what
  //! makes the error fall with resolution on irregular meshes under noise proportional to the
  //! edge length (docs/results.md). 0: no wide step (paper). >= 0.
  double wide_region_scale = 24.0;
  double wide_curvature_radius = 0.4;  //!< >= 0; 0: no such bound
  double wide_noise_radius = 30.0;     //!< >= 0; 0: no such bound
  //! Where fewer than this many points (centre included) are left after pruning, the radius grows
  //! by steps of 1.25x, up to max_region_growth x the radius above: a fixed multiple of the 6-NN
  //! spacing leaves clusters of near-duplicate points with 3-5 points, too few to determine the
  //! fit (paper: no growth, 0). Must be >= 0.
  int min_region_points = 12;
  //! Largest radius of that growth, in units of the region_scale radius. Must be >= 1.
  double max_region_growth = 4.0;
  //! A fit whose samples of non-zero final weight use fewer points than this is
  //! `too_few_samples` (paper: 3, the least that determines the tensor). Must be >= 3.
  int min_fit_points = 6;
  //! A fit whose larger standard error of k1, k2 (CurvatureField::standard_error) exceeds this
  //! many inverse 6-NN spacings (se x spacing > max_standard_error) is `ill_conditioned`: its
  //! samples do not determine the curvature at the scale of the sampling (paper: no such test,
  //! infinity). Must be > 0.
  double max_standard_error = 0.5;
  //! IRLS iteration cap (paper: 50). Must be >= 1. A vertex that reaches it is `not_converged`.
  int max_iterations = 50;
  //! IRLS stops when the cost's relative decrease falls below this (>= 0).
  double tolerance = 1e-6;
  //! Samples other than the one-ring ones get weight 0 when their residual exceeds this many
  //! sigmas (the paper's leverage control: 2). 0 or less: no cutoff.
  double leverage_cutoff = 2.0;
  //! sigma never falls below sigma_floor x the initial guess's sigma (paper: 1, "to ensure
  //! stability"). In [0, 1].
  double sigma_floor = 1.0;
  //! Prior weight 2 / (d1^2 + d2^2 + 2 (prior_offset x l)^2), l = mean 6-NN distance of c: the
  //! constant term of the variance model (paper: 0, a pure 1 / d^2 prior). Must be >= 0.
  double prior_offset = 1.0;
  //! Residual measure (paper: none).
  ResidualScaling residual_scaling = ResidualScaling::none;
  //! Passes of the section 3 normal re-estimation before the final fit: each pass estimates the
  //! curvature of every point with the current normals and replaces them by the re-estimated ones
  //! (paper: 0 for the curvature figures; the normals of its Fig. 9 are one pass). Must be >= 0.
  //! Each pass costs one more estimation of every point. In the re-estimation passes, a centre
  //! whose normal opposes most of its region (all pruned) is re-estimated with its normal reversed.
  int refine_normals = 2;
  //! Fill CurvatureField::diagnostics (iterations, final sigma, mean final weight, samples).
  bool diagnostics = false;
  //! Neighbour weights of the normal re-estimation (paper: sample). The default's weights do not
  //! depend on the centre's own (possibly wrong) normal.
  RobustNormalWeight normal_weight = RobustNormalWeight::point_robust;
  //! Normal-field model of the re-estimation (paper: linear).
  RobustNormalModel normal_model = RobustNormalModel::corrected;
  //! The input normals `NormalMethod::automatic` stands for when estimate_curvature runs this
  //! estimator on a mesh without normals of its own (paper: max1999, as for every method).
  //! Max (1999) weights a face by 1 / (|e1|^2 |e2|^2): beside a near-duplicate vertex the face
  //! with an edge of 1% of the median gets ~10^4 x the weight of the others, and under noise of 2%
  //! of the median edge its orientation is random; area weights give that face almost none.
  NormalMethod mesh_normals = NormalMethod::area;

  //! The data-chosen radius of the normal re-estimation passes (`--region-scale auto`): after the
  //! first pass each vertex's radius is gamma sigma / max|k| (the radius where the normal field's
  //! change |k| R stands gamma = 10 times above the normals' noise scale sigma of the previous
  //! fit), at most alpha = 0.5 radii of curvature and 12 spacings, at least region_scale spacings;
  //! the part of a region beyond region_scale spacings is sampled by its mesh edges only (the cost
  //! of all pairs grows as R^4). The final fit keeps region_scale. See docs/results.md for what it
  //! gains (irregular meshes at high resolution) and costs (2-3x the time).
  void adapt_refinement_region() {
    wide_region_scale = 0.0;
    refine_region_scale = 12.0;
    refine_edges = true;
    refine_curvature_radius = 0.5;
    refine_noise_radius = 10.0;
  }

  //! The paper's exact settings: dense sampling, region 3 x mean 6-NN distance, 50 iterations,
  //! leverage cutoff 2 sigma, residuals as normal differences, pure 1 / d^2 prior, no normal
  //! refinement (and, for robust_normals, the sample weights and linear model of section 3).
  static RobustOptions paper() {
    RobustOptions o;
    o.prior_offset = 0.0;
    o.min_region_points = 0;
    o.min_fit_points = 3;
    o.max_standard_error = std::numeric_limits<double>::infinity();
    o.mesh_normals = NormalMethod::max1999;
    o.refine_normals = 0;
    o.wide_region_scale = 0.0;
    o.normal_weight = RobustNormalWeight::sample;
    o.normal_model = RobustNormalModel::linear;
    o.residual_scaling = ResidualScaling::none;
    return o;
  }
};

//! Robust curvature at every vertex (mesh) or point (cloud) from the given unit outward normals.
//! `topology` must be the topology of `surface` when it is a mesh; for point clouds it is not used
//! (may be null). The returned normals are the ones the final fit used (the re-estimated ones
//! when refine_normals > 0). Statuses: `unreferenced` (mesh vertex without faces), `degenerate`
//! (zero or non-finite normal), `too_few_samples` (fewer than 3 points left in the region, fewer
//! than 3 samples, or fewer than min_fit_points points carrying weight in the final fit),
//! `ill_conditioned` (singular normal equations, or a standard error above max_standard_error /
//! spacing), `not_converged` (iteration cap reached; the estimate is valid), `truncated` (the
//! operating region held more than 512 points, a far outlier's or a hub's, and the nearest 512
//! were kept; the estimate is valid). The field's
//! standard_error holds se(k1), se(k2) per point (0 without an estimate).
//! With `run.derivatives`, also the symmetric 2x2x2 derivative tensor C, fitted to the curvature
//! tensor variation samples S(p2) - S(p1), each tensor re-expressed in c's frame, with the final
//! M-estimation weights; left at zero where that fit is singular.
//! \throw UsageError if the normals' count differs from the points', a mesh comes without its
//! topology (or with one of a different size), edge sampling is asked on a point cloud, or an
//! option is out of range.
CURV_API CurvatureField robust_curvature(const Surface& surface, const MeshTopology* topology,
                                         const std::vector<Vec3>& normals,
                                         const RobustOptions& options = {},
                                         const RunOptions& run = {});

//! Section 3 of the paper: normals re-estimated from the final M-estimation weights,
//! n_c = unit(sum_p w_pc (n_p + dn_pc)) over the region's points p != c, where dn_pc is predicted
//! for dp = c - p by the 3x2 model of equation (4) (rows u, v, w, fitted with the final weights),
//! and w_pc is the final weight of the sample (p, c), or where there is none (edge sampling) the
//! mean final weight of the samples containing p. Runs max(1, options.refine_normals) passes, each
//! on the previous pass's normals. Points whose fit failed keep their input normal; zero normals
//! stay zero. Same preconditions and exceptions as robust_curvature, and UsageError for
//! `run.derivatives`.
CURV_API std::vector<Vec3> robust_normals(const Surface& surface, const MeshTopology* topology,
                                          const std::vector<Vec3>& normals,
                                          const RobustOptions& options = {},
                                          const RunOptions& run = {});

//! The IRLS of one vertex in full, for the paper's Figs. 6-8 and for tests: the fit of `vertex` on
//! the given normals or, with refine_normals > 0, on the normals of that many passes of
//! robust_normals() (made unit again), as robust_curvature's final fit.
struct IrlsTrace {
  VertexStatus status = VertexStatus::ok;
  //! Cost per iterate, each at its own scale sigma: [0] the initial guess, then each accepted
  //! IRLS iterate.
  std::vector<double> cost;
  //! (k1, k2) per iterate, parallel to `cost`.
  std::vector<std::pair<double, double>> k;
  int iterations = 0;          //!< IRLS solves performed (accepted or not)
  double sigma = 0.0;          //!< final scale estimate
  double initial_sigma = 0.0;  //!< scale of the initial guess (the floor of sigma)
  double radius = 0.0;         //!< operating radius rho
  //! Region points kept after pruning, centre first, with their distance from the centre.
  std::vector<int> points;
  std::vector<double> distance;
  std::vector<int> pruned;  //!< region points dropped by the normal tests
  //! Samples as pairs of vertex indices, with per-sample prior, residual under the final tensor,
  //! whether the sample is a one-ring (clouds: centre-to-6-NN) sample, and weights. The robust
  //! weights are the Geman-McLure factor with the leverage cutoff (in [0, 2]); the full weights
  //! multiply the prior in. "initial" = the weights of the first IRLS solve (from the initial
  //! guess), "final" = the weights the final tensor's residuals give.
  std::vector<std::pair<int, int>> samples;
  std::vector<double> prior, residual;
  std::vector<unsigned char> one_ring;
  std::vector<double> initial_robust_weight, final_robust_weight;
  std::vector<double> initial_weight, final_weight;
  //! Per point of `points`: mean final robust weight and mean final full weight of the samples
  //! containing it (0 when none), as the paper's Figs. 6 and 7 colour vertices.
  std::vector<double> point_mean_robust_weight, point_mean_weight;
  VertexCurvature result;  //!< the final estimate at the vertex
};

//! \throw UsageError as robust_curvature, if `vertex` is out of range, or for
//! `run.derivatives`.
CURV_API IrlsTrace robust_trace_vertex(const Surface& surface, const MeshTopology* topology,
                                       const std::vector<Vec3>& normals, int vertex,
                                       const RobustOptions& options = {},
                                       const RunOptions& run = {});

}  // namespace curv
