// Segmentation of synthetic shapes with exact region truth, invariances, determinism, options.
#include "segment/segment_test_util.h"

#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/estimators/estimate.h"
#include "curv/io/read.h"
#include "curv/segment/segment.h"
#include "curv/surfaces/cad_shapes.h"
#include "curv/surfaces/ground_truth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace curv::test {
namespace {

using segment::Segmentation;
using segment::SegmentOptions;

// The criterion of the issue: every true region found (as many labels as regions) and at least
// this fraction of faces right after one-to-one matching.
constexpr double kMinAccuracy = 0.99;

CurvatureField curvature_of(const Surface& mesh, const std::string& method) {
  EstimateOptions eo;
  eo.method = parse_method(method);
  return estimate_curvature(mesh, eo);
}

bool has_method(const std::string& name) {
  for (const auto& m : available_methods())
    if (m.name == name) return true;
  return false;
}

LabeledSurface cylinder_cone(int vertices) {
  GenerateOptions go;
  go.surface = AnalyticSurface::cylinder_cone;
  go.tessellation = Tessellation::regular;
  go.vertices = vertices;
  return cylinder_cone_regions(generate_surface(go));
}

LabeledSurface box(double radius, double spacing) {
  BoxOptions bo;
  bo.fillet_radius = radius;
  bo.spacing = spacing;
  return make_box(bo);
}

void expect_exact_regions(const LabeledSurface& shape, const std::string& method,
                          const std::string& what) {
  const Segmentation s = segment::segment_mesh(shape.mesh, curvature_of(shape.mesh, method));
  EXPECT_EQ(s.num_regions(), static_cast<int>(shape.regions.size())) << what;
  EXPECT_EQ(count_labels(s.face_label), s.num_regions()) << what;
  EXPECT_GE(matched_accuracy(s.face_label, shape.face_region), kMinAccuracy) << what;
}

// --- exact region truth, default options --------------------------------------------------------

TEST(SegmentSynthetic, CylinderConeIsTwoRegions) {
  expect_exact_regions(cylinder_cone(6000), "rusinkiewicz", "cylinder-cone");
}

TEST(SegmentSynthetic, BoxIsSixFaces) {
  expect_exact_regions(box(0.0, 0.05), "rusinkiewicz", "box");
}

TEST(SegmentSynthetic, RoundedBoxIsFacesFilletsAndCorners) {
  // 6 flat faces, 12 cylindrical fillets, 8 spherical corners: tangent-continuous, so only the
  // curvature tells them apart.
  expect_exact_regions(box(0.2, 0.04), "rusinkiewicz", "rounded box");
}

// 5% noise with the robust estimator (the paper's point: the segmentation survives noise).
TEST(SegmentSynthetic, NoisyCylinderConeWithRobust) {
  ASSERT_TRUE(has_method("robust")) << "the robust estimator is not registered";
  LabeledSurface s = cylinder_cone(6000);
  add_noise(s.mesh, 0.05, 11);
  expect_exact_regions(s, "robust", "cylinder-cone, 5% noise");
}

TEST(SegmentSynthetic, NoisyBoxWithRobust) {
  ASSERT_TRUE(has_method("robust")) << "the robust estimator is not registered";
  LabeledSurface s = box(0.0, 0.05);
  add_noise(s.mesh, 0.05, 12);
  expect_exact_regions(s, "robust", "box, 5% noise");
}

TEST(SegmentSynthetic, NoisyRoundedBoxWithRobust) {
  ASSERT_TRUE(has_method("robust")) << "the robust estimator is not registered";
  // The robust operating region spans about three rings each side of a border: the fillets need
  // a dozen segments across to show a plateau.
  LabeledSurface s = box(0.2, 0.03);
  add_noise(s.mesh, 0.05, 13);
  expect_exact_regions(s, "robust", "rounded box, 5% noise");
}

// The stages matter: without relaxation and rectification the borders sit a row off.
TEST(SegmentSynthetic, RelaxationPlacesTangentBorders) {
  const LabeledSurface s = box(0.2, 0.04);
  const CurvatureField field = curvature_of(s.mesh, "rusinkiewicz");
  SegmentOptions bare;
  bare.relax_iterations = 0;
  bare.rectify = false;
  const double a_bare =
      matched_accuracy(segment::segment_mesh(s.mesh, field, bare).face_label, s.face_region);
  const double a_full =
      matched_accuracy(segment::segment_mesh(s.mesh, field).face_label, s.face_region);
  EXPECT_LT(a_bare, 0.98);
  EXPECT_GT(a_full, a_bare + 0.01);
}

// --- statistics --------------------------------------------------------------------------------

TEST(SegmentStats, RegionsCarryTheirCurvature) {
  const LabeledSurface s = box(0.2, 0.04);
  const Segmentation seg = segment::segment_mesh(s.mesh, curvature_of(s.mesh, "rusinkiewicz"));
  ASSERT_EQ(seg.num_regions(), 26);
  // Match each region to its truth by majority and compare the mean curvature.
  double total = 0.0;
  int triangles = 0;
  for (int l = 0; l < seg.num_regions(); ++l) {
    std::vector<int> votes(s.regions.size(), 0);
    for (std::size_t f = 0; f < seg.face_label.size(); ++f)
      if (seg.face_label[f] == l) ++votes[s.face_region[f]];
    const int t = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    const RegionTruth& truth = s.regions[t];
    const auto& r = seg.regions[l];
    // Vertices on region borders carry blurred values: 20% of 1/r (= 5) covers them.
    EXPECT_NEAR(r.mean_k1, truth.k1, 1.0) << truth.name;
    EXPECT_NEAR(r.mean_k2, truth.k2, 1.0) << truth.name;
    total += r.area;
    triangles += r.triangles;
    EXPECT_EQ(r.triangles, r.input_faces);
  }
  double area = 0.0;
  for (const Face& f : s.mesh.faces)
    area += 0.5 * (s.mesh.positions[f[1]] - s.mesh.positions[f[0]])
                      .cross(s.mesh.positions[f[2]] - s.mesh.positions[f[0]])
                      .norm();
  EXPECT_NEAR(total, area, 1e-9 * area);
  EXPECT_EQ(triangles, s.mesh.num_faces());
  EXPECT_NEAR(seg.length_scale, std::sqrt(area), 1e-9);
}

// --- invariances and determinism ---------------------------------------------------------------

TEST(SegmentInvariance, Scaling) {
  const LabeledSurface s = box(0.2, 0.04);
  const Segmentation ref = segment::segment_mesh(s.mesh, curvature_of(s.mesh, "rusinkiewicz"));
  for (double scale : {1e-3, 1e3}) {
    Surface m = s.mesh;
    for (Vec3& p : m.positions) p *= scale;
    const Segmentation seg = segment::segment_mesh(m, curvature_of(m, "rusinkiewicz"));
    EXPECT_EQ(seg.num_regions(), ref.num_regions()) << scale;
    EXPECT_GE(matched_accuracy(seg.face_label, ref.face_label), 0.999) << scale;
  }
}

Surface renumbered(const Surface& m, const std::vector<int>& perm) {
  Surface out = m;
  for (int i = 0; i < m.num_vertices(); ++i) out.positions[perm[i]] = m.positions[i];
  for (Face& f : out.faces)
    for (int& v : f) v = perm[v];
  return out;
}

std::vector<int> shuffled(int n, std::uint64_t seed) {
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::uint64_t x = seed;
  for (int i = n - 1; i > 0; --i) {  // Fisher-Yates with a fixed LCG (portable)
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    std::swap(perm[i], perm[static_cast<int>((x >> 33) % static_cast<std::uint64_t>(i + 1))]);
  }
  return perm;
}

TEST(SegmentInvariance, VertexRenumbering) {
  LabeledSurface s = box(0.2, 0.04);
  add_noise(s.mesh, 0.02, 5);
  const CurvatureField field = curvature_of(s.mesh, "rusinkiewicz");
  const Segmentation ref = segment::segment_mesh(s.mesh, field);
  const std::vector<int> perm = shuffled(s.mesh.num_vertices(), 99);
  const Surface m = renumbered(s.mesh, perm);
  // The same curvature values at the renumbered vertices: the labels are bitwise the same.
  CurvatureField permuted = field;
  for (int i = 0; i < field.size(); ++i) permuted.vertices[perm[i]] = field.vertices[i];
  EXPECT_EQ(segment::segment_mesh(m, permuted).face_label, ref.face_label);
  // Re-estimated (sums in another order): the same regions.
  const Segmentation again = segment::segment_mesh(m, curvature_of(m, "rusinkiewicz"));
  EXPECT_EQ(again.num_regions(), ref.num_regions());
  EXPECT_GE(matched_accuracy(again.face_label, ref.face_label), 0.999);
}

TEST(SegmentDeterminism, OneTopologyForTheEstimateAndTheSegmentation) {
  // The topology the estimate used, given to segment_mesh, changes nothing; another mesh's is
  // refused.
  LabeledSurface s = box(0.2, 0.04);
  add_noise(s.mesh, 0.05, 8);
  const MeshTopology topology(s.mesh);
  EstimateOptions eo;
  eo.method = Method::rusinkiewicz;
  const CurvatureField field = estimate_curvature(s.mesh, eo, {}, &topology);
  const Segmentation a = segment::segment_mesh(s.mesh, field);
  const Segmentation b = segment::segment_mesh(s.mesh, field, {}, &topology);
  EXPECT_EQ(a.face_label, b.face_label);
  EXPECT_EQ(a.input_face_label, b.input_face_label);
  EXPECT_EQ(a.sharp_edge, b.sharp_edge);
  const LabeledSurface other = box(0.3, 0.05);
  const MeshTopology wrong(other.mesh);
  ASSERT_NE(wrong.num_vertices(), s.mesh.num_vertices());
  EXPECT_THROW(segment::segment_mesh(s.mesh, field, {}, &wrong), UsageError);
  EXPECT_THROW(estimate_curvature(s.mesh, eo, {}, &wrong), UsageError);
}

TEST(SegmentDeterminism, SameInputSameLabelsAnyThreadCount) {
  LabeledSurface s = box(0.2, 0.04);
  add_noise(s.mesh, 0.05, 8);
  const CurvatureField field = curvature_of(s.mesh, "rusinkiewicz");
  SegmentOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const Segmentation a = segment::segment_mesh(s.mesh, field, one);
  const Segmentation b = segment::segment_mesh(s.mesh, field, two);
  const Segmentation c = segment::segment_mesh(s.mesh, field, two);
  EXPECT_EQ(a.face_label, b.face_label);
  EXPECT_EQ(b.face_label, c.face_label);
  EXPECT_EQ(a.input_face_label, b.input_face_label);
  ASSERT_EQ(a.cluster_centers.size(), b.cluster_centers.size());
  for (std::size_t i = 0; i < a.cluster_centers.size(); ++i)
    EXPECT_EQ(a.cluster_centers[i], b.cluster_centers[i]);
}

TEST(SegmentLabels, CompactInFirstAppearanceOrder) {
  const LabeledSurface s = box(0.2, 0.05);
  const Segmentation seg = segment::segment_mesh(s.mesh, curvature_of(s.mesh, "rusinkiewicz"));
  int next = 0;
  for (int l : seg.input_face_label) {
    ASSERT_LE(l, next);
    if (l == next) ++next;
  }
  EXPECT_EQ(next, seg.num_regions());
  EXPECT_EQ(seg.face_label, seg.input_face_label);  // triangle input: the same
}

// --- region count R ----------------------------------------------------------------------------

TEST(SegmentRegions, MergesDownToTheRequestedCount) {
  const LabeledSurface s = box(0.2, 0.04);
  const CurvatureField field = curvature_of(s.mesh, "rusinkiewicz");
  for (int r : {26, 14, 6, 1}) {
    SegmentOptions opt;
    opt.regions = r;
    const Segmentation seg = segment::segment_mesh(s.mesh, field, opt);
    EXPECT_EQ(seg.num_regions(), r);
    EXPECT_EQ(count_labels(seg.face_label), r);
    if (r == 26) {
      EXPECT_GE(matched_accuracy(seg.face_label, s.face_region), kMinAccuracy);
    }
  }
}

TEST(SegmentRegions, SharpBordersAreCrossedOnlyToReachTheCount) {
  const LabeledSurface s = box(0.0, 0.05);
  const CurvatureField field = curvature_of(s.mesh, "rusinkiewicz");
  SegmentOptions loose;
  loose.merge_threshold = 1e9;  // any cost, yet never across a mostly sharp border
  EXPECT_EQ(segment::segment_mesh(s.mesh, field, loose).num_regions(), 6);
  SegmentOptions two;
  two.regions = 2;
  const Segmentation seg = segment::segment_mesh(s.mesh, field, two);
  EXPECT_EQ(seg.num_regions(), 2);
  EXPECT_EQ(seg.sharp_merges, 4);
}

// --- polygons ----------------------------------------------------------------------------------

TEST(SegmentPolygons, OneLabelPerInputPolygon) {
  // A cube of 6 x 8 x 8 quads (each side a 8 x 8 grid) written as OFF quads.
  const int n = 8;
  std::string off;
  std::vector<Vec3> pts;
  std::vector<std::array<int, 4>> quads;
  std::map<std::tuple<int, int, int>, int> index;
  auto vid = [&](int i, int j, int k) {
    auto key = std::make_tuple(i, j, k);
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    pts.emplace_back(i / double(n), j / double(n), k / double(n));
    return index[key] = static_cast<int>(pts.size()) - 1;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          auto node = [&](int da, int db) {
            int c[3];
            c[axis] = side * n;
            c[(axis + 1) % 3] = a + da;
            c[(axis + 2) % 3] = b + db;
            return vid(c[0], c[1], c[2]);
          };
          std::array<int, 4> q{node(0, 0), node(1, 0), node(1, 1), node(0, 1)};
          if (side == 0) std::swap(q[1], q[3]);
          quads.push_back(q);
        }
  off = "OFF\n" + std::to_string(pts.size()) + " " + std::to_string(quads.size()) + " 0\n";
  for (const Vec3& p : pts)
    off += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  for (const auto& q : quads)
    off += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
           " " + std::to_string(q[3]) + "\n";
  const Surface mesh = read_surface_from_memory("cube.off", off);
  ASSERT_EQ(mesh.input_face_count, 6 * n * n);
  ASSERT_EQ(mesh.num_faces(), 2 * 6 * n * n);
  const Segmentation seg = segment::segment_mesh(mesh, curvature_of(mesh, "rusinkiewicz"));
  ASSERT_EQ(static_cast<int>(seg.input_face_label.size()), mesh.input_face_count);
  for (int t = 0; t < mesh.num_faces(); ++t)
    EXPECT_EQ(seg.face_label[t], seg.input_face_label[mesh.face_source[t]]);
  EXPECT_EQ(seg.num_regions(), 6);
  for (const auto& r : seg.regions) {
    EXPECT_EQ(r.input_faces, n * n);
    EXPECT_EQ(r.triangles, 2 * n * n);
  }
}

// --- preconditions -----------------------------------------------------------------------------

TEST(SegmentOptionsCheck, BadRequestsThrow) {
  const LabeledSurface s = box(0.0, 0.25);
  const CurvatureField field = curvature_of(s.mesh, "rusinkiewicz");
  auto with = [&](auto set) {
    SegmentOptions o;
    set(o);
    return o;
  };
  EXPECT_THROW(
      segment::segment_mesh(s.mesh, field, with([](SegmentOptions& o) { o.clusters = 0; })),
      UsageError);
  EXPECT_THROW(
      segment::segment_mesh(s.mesh, field, with([](SegmentOptions& o) { o.regions = -1; })),
      UsageError);
  EXPECT_THROW(
      segment::segment_mesh(s.mesh, field, with([](SegmentOptions& o) { o.merge_threshold = -1; })),
      UsageError);
  EXPECT_THROW(
      segment::segment_mesh(s.mesh, field, with([](SegmentOptions& o) { o.sharp_angle = 200; })),
      UsageError);
  EXPECT_THROW(
      segment::segment_mesh(s.mesh, field, with([](SegmentOptions& o) { o.curvature_scale = 0; })),
      UsageError);
  CurvatureField shorter = field;
  shorter.vertices.pop_back();
  EXPECT_THROW(segment::segment_mesh(s.mesh, shorter), UsageError);
  Surface cloud;
  cloud.kind = SurfaceKind::point_cloud;
  cloud.positions = s.mesh.positions;
  EXPECT_THROW(segment::segment_mesh(cloud, field), UsageError);
  Surface flat = s.mesh;
  for (Vec3& p : flat.positions) p = Vec3(1, 2, 3);
  EXPECT_THROW(segment::segment_mesh(flat, field), InputError);
}

}  // namespace
}  // namespace curv::test
