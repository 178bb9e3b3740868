// The factories of caller-built surfaces (core/make_surface.h) and validate_surface, and that
// the library's entry points refuse a hand-built mesh with a bad face index (an InputError, not a
// crash: the topology every mesh method builds checks its indices).
#include "curv/core/make_surface.h"
#include "curv/core/topology.h"
#include "curv/estimators/estimate.h"
#include "curv/normals/normals.h"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace curv {
namespace {

// A unit square in the plane z = 0 as two triangles.
std::vector<Vec3> square() { return {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}; }

template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MakeSurface, MeshFromVectors) {
  const Surface s = make_mesh(square(), std::vector<Face>{{0, 1, 2}, {0, 2, 3}});
  EXPECT_TRUE(s.is_mesh());
  EXPECT_EQ(s.num_vertices(), 4);
  ASSERT_EQ(s.num_faces(), 2);
  EXPECT_EQ(s.face_source, (std::vector<int>{0, 1}));
  EXPECT_EQ(s.input_face_count, 2);
}

TEST(MakeSurface, PolygonsAreFanTriangulatedWithTheirSources) {
  const std::vector<std::vector<int>> polygons = {{0, 1, 2, 3}, {0, 2, 1}};
  const Surface s = make_mesh(square(), polygons);
  ASSERT_EQ(s.num_faces(), 3);
  EXPECT_EQ(s.faces[0], (Face{0, 1, 2}));
  EXPECT_EQ(s.faces[1], (Face{0, 2, 3}));
  EXPECT_EQ(s.faces[2], (Face{0, 2, 1}));
  EXPECT_EQ(s.face_source, (std::vector<int>{0, 0, 1}));
  EXPECT_EQ(s.input_face_count, 2);
  const std::vector<std::vector<int>> bad = {{0, 1}};
  EXPECT_NE(input_error([&] { make_mesh(square(), bad); }).find("polygon 0: 2 corners"),
            std::string::npos);
}

TEST(MakeSurface, EigenMatricesOfAnyScalarType) {
  Eigen::MatrixXf Vf(4, 3);
  Vf << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, 3> F64(2, 3);
  F64 << 0, 1, 2, 0, 2, 3;
  const Surface a = make_mesh(Vf, F64);
  Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Fi(2, 3);
  Fi << 0, 1, 2, 0, 2, 3;
  Eigen::MatrixXd Vd = Vf.cast<double>();
  const Surface b = make_mesh(Vd, Fi);
  Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3> Fu = Fi.cast<std::uint32_t>();
  const Surface c = make_mesh(Vd, Fu);
  for (const Surface* s : {&a, &b, &c}) {
    ASSERT_EQ(s->num_vertices(), 4);
    ASSERT_EQ(s->num_faces(), 2);
    EXPECT_EQ(s->faces[1], (Face{0, 2, 3}));
    EXPECT_EQ(s->positions[2], Vec3(1, 1, 0));
  }
  const Surface cloud = make_point_cloud(Vd, Vd);
  EXPECT_FALSE(cloud.is_mesh());
  EXPECT_TRUE(cloud.has_normals());
  EXPECT_EQ(make_point_cloud(Vf).num_vertices(), 4);
}

TEST(MakeSurface, BadShapesAndIndicesAreInputErrors) {
  Eigen::MatrixXd V2(4, 2);
  V2.setZero();
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 2;
  EXPECT_NE(input_error([&] { make_mesh(V2, F); }).find("V: expected 3 columns, got 2"),
            std::string::npos);
  Eigen::MatrixXd V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  Eigen::MatrixXi F4(1, 4);
  F4 << 0, 1, 2, 3;
  EXPECT_NE(input_error([&] { make_mesh(V, F4); }).find("F: expected 3 columns"),
            std::string::npos);
  F << 0, 1, 1000000;
  EXPECT_NE(input_error([&] { make_mesh(V, F); }).find("face 0: vertex index 1000000 out of range"),
            std::string::npos);
  F << 0, -1, 2;
  EXPECT_NE(input_error([&] { make_mesh(V, F); }).find("vertex index -1"), std::string::npos);
  Eigen::Matrix<std::int64_t, 1, 3> big;
  big << 0, 1, std::int64_t{1} << 40;
  EXPECT_NE(input_error([&] { make_mesh(V, big); }).find("out of range"), std::string::npos);
  V(2, 1) = std::numeric_limits<double>::quiet_NaN();
  F << 0, 1, 2;
  EXPECT_NE(input_error([&] { make_mesh(V, F); }).find("vertex 2: position is not finite"),
            std::string::npos);
  EXPECT_NE(input_error([&] {
              make_point_cloud(square(), {Vec3(0, 0, 1)});
            }).find("1 normals for 4 vertices"),
            std::string::npos);
}

TEST(ValidateSurface, AcceptsWellFormedAndNamesTheFirstFault) {
  Surface s = make_mesh(square(), std::vector<Face>{{0, 1, 2}, {0, 2, 3}});
  EXPECT_NO_THROW(validate_surface(s));
  s.faces.push_back({0, 0, 1});  // degenerate: allowed, as in files
  s.face_source.push_back(1);
  EXPECT_NO_THROW(validate_surface(s));
  s.face_source.pop_back();
  EXPECT_NE(input_error([&] { validate_surface(s); }).find("2 face sources for 3 faces"),
            std::string::npos);
  s.face_source.push_back(7);
  EXPECT_NE(input_error([&] { validate_surface(s); }).find("source polygon 7 out of range"),
            std::string::npos);
  Surface cloud = make_point_cloud(square());
  cloud.faces.push_back({0, 1, 2});
  EXPECT_NE(input_error([&] { validate_surface(cloud); }).find("a point cloud with 1 faces"),
            std::string::npos);
}

TEST(ValidateSurface, EntryPointsRefuseAHandBuiltMeshWithABadIndex) {
  for (int bad : {1000000, -1, 4}) {
    Surface s;
    s.positions = square();
    s.faces = {{0, 1, 2}, {0, 2, bad}};
    const std::string msg = "face 1: vertex index " + std::to_string(bad) + " out of range";
    EXPECT_NE(input_error([&] { MeshTopology t(s); }).find(msg), std::string::npos) << bad;
    for (Method m : {Method::robust, Method::rusinkiewicz, Method::cubic, Method::normal_cycle}) {
      EstimateOptions o;
      o.method = m;
      EXPECT_NE(input_error([&] { estimate_curvature(s, o); }).find(msg), std::string::npos)
          << name_of(m) << " " << bad;
    }
    EXPECT_NE(input_error([&] { vertex_normals(s, nullptr, NormalOptions{}); }).find(msg),
              std::string::npos)
        << bad;
  }
}

}  // namespace
}  // namespace curv
