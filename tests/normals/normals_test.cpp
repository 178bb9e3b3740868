// Vertex normals: Max (1999), area, angle, input and PCA (with MST orientation), against exact
// normals of shapes built here.
#include "curv/normals/normals.h"
#include "curv/core/error.h"
#include "curv/core/topology.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace curv {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// Rounding-level agreement for normals that are exact in exact arithmetic.
constexpr double kExactRad = 1e-12;

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// ---------------------------------------------------------------------------------------------
// Shapes

// Icosphere: an icosahedron whose faces are split in 4, `level` times, every vertex projected on
// the unit sphere. Faces counter-clockwise seen from outside.
Surface icosphere(int level) {
  Surface s;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  s.positions = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : s.positions) p.normalize();
  s.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      s.positions.push_back((s.positions[a] + s.positions[b]).normalized());
      const int id = static_cast<int>(s.positions.size()) - 1;
      mid.emplace(key, id);
      return id;
    };
    std::vector<Face> next;
    for (const Face& f : s.faces) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    s.faces = std::move(next);
  }
  set_identity_face_source(s);
  return s;
}

// An irregular mesh with every vertex on the unit sphere: an icosphere whose vertices are moved
// tangentially at random (up to `amount` x the edge length) and projected back.
Surface irregular_sphere(int level, double amount, unsigned seed) {
  Surface s = icosphere(level);
  const double edge = (s.positions[s.faces[0][0]] - s.positions[s.faces[0][1]]).norm();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& p : s.positions) {
    Vec3 d(u(rng), u(rng), u(rng));
    d -= d.dot(p) * p;
    p = (p + amount * edge * d).normalized();
  }
  return s;
}

Surface reversed(Surface s) {
  for (auto& f : s.faces) std::swap(f[1], f[2]);
  return s;
}

// Regular tetrahedron centred at the origin, outward winding.
Surface tetrahedron() {
  Surface s;
  s.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  s.faces = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}};
  set_identity_face_source(s);
  return s;
}

// Cube [-1, 1]^3 centred at the origin, 12 outward triangles (diagonals chosen unevenly).
Surface cube() {
  Surface s;
  for (int i = 0; i < 8; ++i)
    s.positions.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  s.faces = {{0, 2, 3}, {0, 3, 1},   // z = -1
             {4, 5, 7}, {4, 7, 6},   // z = +1
             {0, 1, 5}, {0, 5, 4},   // y = -1
             {2, 6, 7}, {2, 7, 3},   // y = +1
             {0, 4, 6}, {0, 6, 2},   // x = -1
             {1, 3, 7}, {1, 7, 5}};  // x = +1
  set_identity_face_source(s);
  return s;
}

// Flat nx x ny unit grid in z = 0, counter-clockwise seen from +z.
Surface flat_grid(int nx, int ny) {
  Surface s;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) s.positions.emplace_back(i, j, 0.0);
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i;
      s.faces.push_back({a, a + 1, a + nx + 1});
      s.faces.push_back({a, a + nx + 1, a + nx});
    }
  set_identity_face_source(s);
  return s;
}

Surface cloud(std::vector<Vec3> pts) {
  Surface s;
  s.kind = SurfaceKind::point_cloud;
  s.positions = std::move(pts);
  return s;
}

// Fibonacci points on the sphere of centre c and radius r (near-uniform, no symmetry).
std::vector<Vec3> fibonacci_sphere(int n, const Vec3& c = Vec3::Zero(), double r = 1.0) {
  std::vector<Vec3> p;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double rho = std::sqrt(1.0 - z * z);
    p.push_back(c + r * Vec3(rho * std::cos(golden * i), rho * std::sin(golden * i), z));
  }
  return p;
}

// Random area-uniform points on the torus R = 4, r = 1 around the z axis, with exact normals.
void torus_cloud(int n, unsigned seed, std::vector<Vec3>& pts, std::vector<Vec3>& normals) {
  const double R = 4.0, r = 1.0;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  pts.clear();
  normals.clear();
  while (static_cast<int>(pts.size()) < n) {
    const double u = 2 * std::numbers::pi * u01(rng), v = 2 * std::numbers::pi * u01(rng);
    // Area element (R + r cos v): rejection for uniform area density.
    if (u01(rng) * (R + r) > R + r * std::cos(v)) continue;
    const Vec3 nrm(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
    pts.push_back(Vec3(R * std::cos(u), R * std::sin(u), 0.0) + r * nrm);
    normals.push_back(nrm);
  }
}

struct ErrorStats {
  double max_rad = 0.0;
  int inward = 0;  // normals with a negative dot with the exact one
  int zero = 0;
};

ErrorStats compare(const std::vector<Vec3>& got, const std::vector<Vec3>& exact) {
  ErrorStats st;
  EXPECT_EQ(got.size(), exact.size());
  for (size_t i = 0; i < got.size() && i < exact.size(); ++i) {
    if (got[i].isZero(0.0)) {
      ++st.zero;
      continue;
    }
    EXPECT_NEAR(got[i].norm(), 1.0, 1e-14);
    if (got[i].dot(exact[i]) < 0) ++st.inward;
    st.max_rad = std::max(st.max_rad, angle_between(got[i], exact[i]));
  }
  return st;
}

std::vector<Vec3> sphere_truth(const std::vector<Vec3>& p, const Vec3& c = Vec3::Zero()) {
  std::vector<Vec3> n;
  for (const auto& x : p) n.push_back((x - c).normalized());
  return n;
}

std::vector<Vec3> normals_of(const Surface& s, NormalMethod m, const MeshTopology* t = nullptr,
                             int k = 12) {
  NormalOptions o;
  o.method = m;
  o.pca_neighbors = k;
  return vertex_normals(s, t, o);
}

// ---------------------------------------------------------------------------------------------
// Mesh methods

TEST(MaxNormals, ExactOnIcosphereAtEveryLevel) {
  // Max (1999): the weighting is exact for any vertex whose one-ring lies on a sphere through it.
  for (int level = 0; level <= 4; ++level) {
    const Surface s = icosphere(level);
    const MeshTopology t(s);
    const ErrorStats st =
        compare(normals_of(s, NormalMethod::max1999, &t), sphere_truth(s.positions));
    EXPECT_LT(st.max_rad, kExactRad) << "level " << level;
    EXPECT_LT(st.max_rad, 0.5 * kDeg);
    EXPECT_EQ(st.inward, 0);
    EXPECT_EQ(st.zero, 0);
  }
}

TEST(MaxNormals, ExactOnIrregularSphereMesh) {
  // The classic property holds for irregular one-rings too, where area and angle weights are off.
  const Surface s = irregular_sphere(3, 0.3, 2024);
  const MeshTopology t(s);
  EXPECT_EQ(t.num_boundary_edges(), 0);
  for (const auto& n : face_normals(s)) ASSERT_FALSE(n.isZero(0.0));
  const auto truth = sphere_truth(s.positions);
  const ErrorStats mx = compare(normals_of(s, NormalMethod::max1999, &t), truth);
  EXPECT_LT(mx.max_rad, kExactRad);
  const ErrorStats area = compare(normals_of(s, NormalMethod::area, &t), truth);
  const ErrorStats angle = compare(normals_of(s, NormalMethod::angle, &t), truth);
  EXPECT_GT(area.max_rad, 0.05 * kDeg) << "the mesh should be irregular enough to tell";
  EXPECT_GT(angle.max_rad, 0.05 * kDeg);
  EXPECT_LT(area.max_rad, 5 * kDeg);
  EXPECT_LT(angle.max_rad, 5 * kDeg);
}

TEST(MaxNormals, NotExactOffTheSphere) {
  // On an ellipsoid the Max normal is only approximate: the exactness above is not a tautology.
  Surface s = icosphere(3);
  for (auto& p : s.positions) p = Vec3(2.0 * p.x(), p.y(), 0.5 * p.z());
  const MeshTopology t(s);
  std::vector<Vec3> truth;
  for (const auto& p : s.positions)
    truth.push_back(Vec3(p.x() / 4.0, p.y(), p.z() * 4.0).normalized());
  const ErrorStats st = compare(normals_of(s, NormalMethod::max1999, &t), truth);
  EXPECT_GT(st.max_rad, 1e-4);
  EXPECT_LT(st.max_rad, 5 * kDeg);
  EXPECT_EQ(st.inward, 0);
}

TEST(AreaAngleNormals, ConvergeOnIcosphere) {
  // Level 1 is exact by symmetry (every vertex sits on a mirror-symmetric ring); from level 2 on
  // the error is first order: it halves with each subdivision (measured 1.35, 0.68, 0.34, 0.17
  // degrees for area; 0.60, 0.30, 0.15, 0.075 for angle).
  constexpr double kFirstOrderRatio = 0.6;  // expected 0.5
  for (NormalMethod m : {NormalMethod::area, NormalMethod::angle}) {
    double previous = 0.0;
    for (int level = 1; level <= 5; ++level) {
      const Surface s = icosphere(level);
      const MeshTopology t(s);
      const ErrorStats st = compare(normals_of(s, m, &t), sphere_truth(s.positions));
      EXPECT_EQ(st.inward, 0);
      if (level == 1) {
        EXPECT_LT(st.max_rad, kExactRad) << name_of(m);
      }
      if (level >= 3) {
        EXPECT_LT(st.max_rad, kFirstOrderRatio * previous) << name_of(m) << " level " << level;
      }
      if (level == 4) {
        EXPECT_LT(st.max_rad, 0.5 * kDeg) << name_of(m);
      }
      previous = st.max_rad;
    }
  }
}

TEST(MeshNormals, AllMethodsPointOutwardOnTheSphere) {
  const Surface s = irregular_sphere(3, 0.3, 7);
  const MeshTopology t(s);
  const auto truth = sphere_truth(s.positions);
  for (NormalMethod m : {NormalMethod::automatic, NormalMethod::max1999, NormalMethod::area,
                         NormalMethod::angle, NormalMethod::pca}) {
    const ErrorStats st = compare(normals_of(s, m, &t), truth);
    EXPECT_EQ(st.inward, 0) << name_of(m);
    EXPECT_EQ(st.zero, 0) << name_of(m);
    EXPECT_LT(st.max_rad, 5 * kDeg) << name_of(m);
    // Reversed winding: every method follows it.
    const Surface r = reversed(s);
    const ErrorStats rs = compare(normals_of(r, m, &t), truth);
    EXPECT_EQ(rs.inward, s.num_vertices()) << name_of(m);
  }
}

TEST(MeshNormals, SerialAndParallelPathsAgreeBitwise) {
  // Without a topology the face loop runs serially; with one, per vertex in parallel.
  const Surface s = irregular_sphere(3, 0.3, 99);
  const MeshTopology t(s);
  for (NormalMethod m : {NormalMethod::max1999, NormalMethod::area, NormalMethod::angle}) {
    const auto a = normals_of(s, m, &t);
    const auto b = normals_of(s, m, nullptr);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << name_of(m) << " vertex " << i;
  }
}

TEST(MeshNormals, FlatGridIsPlusZ) {
  const Surface s = flat_grid(6, 5);
  const MeshTopology t(s);
  for (NormalMethod m :
       {NormalMethod::max1999, NormalMethod::area, NormalMethod::angle, NormalMethod::pca}) {
    for (const auto& n : normals_of(s, m, &t))
      EXPECT_LT((n - Vec3(0, 0, 1)).norm(), 1e-14) << name_of(m);
    for (const auto& n : normals_of(reversed(s), m, &t))
      EXPECT_LT((n - Vec3(0, 0, -1)).norm(), 1e-14) << name_of(m);
  }
}

TEST(MeshNormals, TetrahedronAndCubeBySymmetry) {
  {
    const Surface s = tetrahedron();
    const auto truth = sphere_truth(s.positions);
    for (NormalMethod m : {NormalMethod::max1999, NormalMethod::area, NormalMethod::angle}) {
      EXPECT_LT(compare(normals_of(s, m), truth).max_rad, kExactRad) << name_of(m);
    }
    const auto fn = face_normals(s);
    ASSERT_EQ(fn.size(), 4u);
    // Each face normal points away from the opposite vertex.
    const int opposite[] = {3, 1, 2, 0};
    for (int f = 0; f < 4; ++f)
      EXPECT_LT(angle_between(fn[f], -s.positions[opposite[f]]), kExactRad) << "face " << f;
  }
  {
    // Cube corners: each square adds n (one right-angle corner, or two 45-degree corners with
    // Max weights 1/2 each), so Max and angle give the diagonal exactly whatever the diagonals;
    // area weights do not (one triangle or two per square).
    const Surface s = cube();
    const auto truth = sphere_truth(s.positions);
    EXPECT_LT(compare(normals_of(s, NormalMethod::max1999), truth).max_rad, kExactRad);
    EXPECT_LT(compare(normals_of(s, NormalMethod::angle), truth).max_rad, kExactRad);
    const ErrorStats area = compare(normals_of(s, NormalMethod::area), truth);
    EXPECT_GT(area.max_rad, 1 * kDeg);
    EXPECT_EQ(area.inward, 0);
  }
}

TEST(MeshNormals, DegenerateFacesAreSkippedAndLonelyVerticesGetZero) {
  const Surface clean = cube();
  Surface s = clean;
  s.positions.emplace_back(0.0, -1.0, -1.0);  // 8: midpoint of edge 0-1, only in a zero-area face
  s.positions.emplace_back(5.0, 5.0, 5.0);    // 9: unreferenced
  s.faces.push_back({0, 8, 1});               // collinear: zero area
  s.faces.push_back({2, 2, 6});               // repeated index
  s.faces.push_back({3, 7, 3});
  set_identity_face_source(s);
  const MeshTopology t(s);
  EXPECT_EQ(t.num_degenerate_faces(), 2);
  for (NormalMethod m :
       {NormalMethod::max1999, NormalMethod::area, NormalMethod::angle, NormalMethod::pca}) {
    const auto a = normals_of(clean, m);
    const auto b = normals_of(s, m, &t);
    ASSERT_EQ(b.size(), 10u);
    // (PCA over the cube's corners is isotropic, its direction arbitrary: only the zeros count.)
    if (m != NormalMethod::pca) {
      for (int v = 0; v < 8; ++v) EXPECT_EQ(a[v], b[v]) << name_of(m) << " vertex " << v;
    }
    EXPECT_EQ(b[8], Vec3::Zero()) << name_of(m);
    EXPECT_EQ(b[9], Vec3::Zero()) << name_of(m);
  }
  const auto fn = face_normals(s);
  EXPECT_EQ(fn[12], Vec3::Zero());
  EXPECT_EQ(fn[13], Vec3::Zero());
  EXPECT_EQ(fn[14], Vec3::Zero());
  EXPECT_LT(angle_between(fn[0], Vec3(0, 0, -1)), kExactRad);
}

TEST(MeshNormals, RejectedOnPointClouds) {
  const Surface c = cloud(fibonacci_sphere(50));
  for (NormalMethod m : {NormalMethod::max1999, NormalMethod::area, NormalMethod::angle})
    EXPECT_THROW(normals_of(c, m), UsageError) << name_of(m);
  const Surface s = tetrahedron();
  const Surface other = cube();
  const MeshTopology wrong(other);
  EXPECT_THROW(normals_of(s, NormalMethod::max1999, &wrong), UsageError);
}

// ---------------------------------------------------------------------------------------------
// Input normals, method names

TEST(InputNormals, CopiedNormalisedAndChosenAutomatically) {
  Surface s = tetrahedron();
  EXPECT_THROW(normals_of(s, NormalMethod::input), UsageError);
  s.normals = {{2, 0, 0}, {0, -3, 0}, {0, 0, 0}, {1, 1, 0}};
  for (NormalMethod m : {NormalMethod::input, NormalMethod::automatic}) {
    const auto n = normals_of(s, m);
    EXPECT_EQ(n[0], Vec3(1, 0, 0));
    EXPECT_EQ(n[1], Vec3(0, -1, 0));
    EXPECT_EQ(n[2], Vec3::Zero());
    EXPECT_NEAR((n[3] - Vec3(1, 1, 0) / std::sqrt(2.0)).norm(), 0.0, 1e-15);
  }
  s.normals.pop_back();
  EXPECT_THROW(normals_of(s, NormalMethod::input), UsageError);
  // Automatic without input normals: Max on meshes.
  const Surface plain = irregular_sphere(2, 0.3, 5);
  EXPECT_EQ(normals_of(plain, NormalMethod::automatic), normals_of(plain, NormalMethod::max1999));
}

TEST(NormalMethodNames, RoundTripAndRejectUnknown) {
  for (NormalMethod m : {NormalMethod::automatic, NormalMethod::input, NormalMethod::max1999,
                         NormalMethod::area, NormalMethod::angle, NormalMethod::pca})
    EXPECT_EQ(parse_normal_method(name_of(m)), m);
  EXPECT_EQ(name_of(NormalMethod::max1999), "max");
  EXPECT_EQ(name_of(NormalMethod::automatic), "auto");
  EXPECT_THROW(parse_normal_method("Max"), UsageError);
  EXPECT_THROW(parse_normal_method(""), UsageError);
  EXPECT_THROW(parse_normal_method("max1999"), UsageError);
}

// ---------------------------------------------------------------------------------------------
// PCA normals on point clouds

TEST(PcaNormals, SphereCloudAccurateAndOutward) {
  // With k = 12 the kNN set is not balanced around the point, so the plane fit is first-order
  // accurate: the maximum error falls as the spacing h ~ 1/sqrt(n) (measured 1.57 degrees at
  // 3000 points, 0.86 at 10000, 0.50 at 30000).
  for (const auto& [c, r] : {std::pair{Vec3(0, 0, 0), 1.0}, std::pair{Vec3(10, -5, 3), 2.0}}) {
    const auto pts = fibonacci_sphere(10000, c, r);
    const Surface s = cloud(pts);
    const ErrorStats st = compare(normals_of(s, NormalMethod::pca), sphere_truth(pts, c));
    EXPECT_EQ(st.inward, 0);
    EXPECT_EQ(st.zero, 0);
    EXPECT_LT(st.max_rad, 1.0 * kDeg) << "centre " << c.transpose();
    // automatic = pca on clouds without normals
    EXPECT_EQ(normals_of(s, NormalMethod::automatic), normals_of(s, NormalMethod::pca));
  }
  const auto coarse = fibonacci_sphere(3000), fine = fibonacci_sphere(30000);
  const double e_coarse =
      compare(normals_of(cloud(coarse), NormalMethod::pca), sphere_truth(coarse)).max_rad;
  const double e_fine =
      compare(normals_of(cloud(fine), NormalMethod::pca), sphere_truth(fine)).max_rad;
  constexpr double kFirstOrderRatio = 0.45;  // expected 1/sqrt(10) = 0.32 for 10x the points
  EXPECT_LT(e_fine, kFirstOrderRatio * e_coarse);
}

TEST(PcaNormals, TorusCloudConsistentlyOutward) {
  // The torus is the hard case for orientation: a hole, a concave inner side, and at 2000 random
  // points a spacing of ~0.2 against a tube radius of 1. Every normal must come out outward.
  // Random sampling clumps, so the kNN sets are lopsided and the error is first order in the
  // spacing (measured mean 4.3 degrees at 2000 points, 2.1 at 8000, 0.66 at 80000).
  double previous_mean = 0.0;
  for (int n : {2000, 8000}) {
    std::vector<Vec3> pts, truth;
    torus_cloud(n, 31, pts, truth);
    const auto normals = normals_of(cloud(pts), NormalMethod::pca);
    const ErrorStats st = compare(normals, truth);
    EXPECT_EQ(st.zero, 0);
    EXPECT_EQ(st.inward, 0) << n << " points: MST propagation flipped some normals";
    double mean = 0.0;
    for (int i = 0; i < n; ++i) mean += angle_between(normals[i], truth[i]) / n;
    if (n == 8000) {
      EXPECT_LT(mean, 3.0 * kDeg);
      constexpr double kFirstOrderRatio = 0.65;  // expected 0.5 for 4x the points
      EXPECT_LT(mean, kFirstOrderRatio * previous_mean);
    }
    previous_mean = mean;
  }
}

TEST(PcaNormals, EachComponentOrientedOnItsOwn) {
  auto pts = fibonacci_sphere(1500, Vec3(0, 0, 0), 1.0);
  const auto far = fibonacci_sphere(1000, Vec3(6, 1, -2), 0.7);
  pts.insert(pts.end(), far.begin(), far.end());
  std::vector<Vec3> truth = sphere_truth(std::vector<Vec3>(pts.begin(), pts.begin() + 1500));
  const auto t2 = sphere_truth(far, Vec3(6, 1, -2));
  truth.insert(truth.end(), t2.begin(), t2.end());
  const ErrorStats st = compare(normals_of(cloud(pts), NormalMethod::pca), truth);
  EXPECT_EQ(st.inward, 0);
  EXPECT_EQ(st.zero, 0);
}

TEST(PcaNormals, InputNormalsChooseTheSign) {
  // Input normals inward on the first sphere, outward on the second, each with 30% of them
  // flipped: the majority of each component decides its sign; the PCA directions stay.
  const auto a = fibonacci_sphere(1500, Vec3(0, 0, 0), 1.0);
  const auto b = fibonacci_sphere(1500, Vec3(5, 0, 0), 1.0);
  const auto ta = sphere_truth(a), tb = sphere_truth(b, Vec3(5, 0, 0));
  Surface bare = cloud(a);
  bare.positions.insert(bare.positions.end(), b.begin(), b.end());
  std::vector<Vec3> outward = ta;
  outward.insert(outward.end(), tb.begin(), tb.end());
  // Without input normals both spheres come out outward.
  const auto plain = normals_of(bare, NormalMethod::pca);
  EXPECT_EQ(compare(plain, outward).inward, 0);

  Surface s = bare;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int i = 0; i < 3000; ++i) {
    const Vec3 t = i < 1500 ? Vec3(-ta[i]) : tb[i - 1500];
    s.normals.push_back(u01(rng) < 0.3 ? Vec3(-t) : t);
  }
  const auto voted = normals_of(s, NormalMethod::pca);
  for (int i = 0; i < 3000; ++i) EXPECT_EQ(voted[i], i < 1500 ? Vec3(-plain[i]) : plain[i]) << i;
  // Automatic with input normals takes them as they are (30% flipped).
  const auto as_input = normals_of(s, NormalMethod::automatic);
  for (int i = 0; i < 3000; ++i) EXPECT_LT((as_input[i] - s.normals[i]).norm(), 1e-15) << i;
}

TEST(PcaNormals, PlanarCloudFollowsTheConventionAndLinesGetZero) {
  std::vector<Vec3> plane;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i)
      plane.emplace_back(i * 0.1 + 0.01 * ((i * 7 + j * 3) % 5), j * 0.1, 0.0);
  for (const auto& n : normals_of(cloud(plane), NormalMethod::pca)) {
    EXPECT_NEAR(n.z(), 1.0, 1e-12);
  }
  std::vector<Vec3> line;
  for (int i = 0; i < 30; ++i) line.emplace_back(i, 2.0 * i, -i);
  for (const auto& n : normals_of(cloud(line), NormalMethod::pca)) EXPECT_EQ(n, Vec3::Zero());
  EXPECT_THROW(normals_of(cloud(plane), NormalMethod::pca, nullptr, 2), UsageError);
}

TEST(PcaNormals, Deterministic) {
  std::vector<Vec3> pts, truth;
  torus_cloud(3000, 8, pts, truth);
  const Surface s = cloud(pts);
  EXPECT_EQ(normals_of(s, NormalMethod::pca), normals_of(s, NormalMethod::pca));
}

// Run with --gtest_also_run_disabled_tests: the 1M-point budget of the brief.
TEST(PcaNormals, DISABLED_MillionPointTorusTiming) {
  std::vector<Vec3> pts, truth;
  torus_cloud(1000000, 5, pts, truth);
  const Surface s = cloud(pts);
  const auto t0 = std::chrono::steady_clock::now();
  const auto n = normals_of(s, NormalMethod::pca);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const ErrorStats st = compare(n, truth);
  std::printf("1M-point torus PCA normals: %.2f s, max error %.3f deg, %d inward\n", sec,
              st.max_rad / kDeg, st.inward);
  EXPECT_EQ(st.inward, 0);
}

}  // namespace
}  // namespace curv
