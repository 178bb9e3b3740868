// estimate_curvature's method enum: names, parsing, the table of methods.
#include "curv/estimators/estimate.h"
#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "field_checks.h"
#include "surfaces/surface_test_util.h"

#include <gtest/gtest.h>

#include <string>

namespace curv {
namespace {

TEST(Estimate, MethodNamesRoundTrip) {
  // The names are a contract of the `curv` command.
  const std::vector<std::pair<Method, std::string>> contract = {
      {Method::robust, "robust"},
      {Method::robust_edge, "robust-edge"},
      {Method::rusinkiewicz, "rusinkiewicz"},
      {Method::normal_cycle, "normal-cycle"},
      {Method::normal_cycle_ball, "normal-cycle-ball"},
      {Method::cubic, "cubic"}};
  ASSERT_EQ(available_methods().size(), contract.size());
  for (size_t i = 0; i < contract.size(); ++i) {
    const auto& [m, name] = contract[i];
    EXPECT_EQ(name_of(m), name);
    EXPECT_EQ(parse_method(name), m);
    EXPECT_EQ(parse_method(name_of(m)), m);
    EXPECT_EQ(available_methods()[i].method, m);
    EXPECT_EQ(method_info(m).name, name);
  }
}

TEST(Estimate, UnknownMethodNameListsTheKnownOnes) {
  for (const char* bad : {"", "Robust", "robust_edge", "normal-cycle-one-ring", "robust "}) {
    try {
      parse_method(bad);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const UsageError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("unknown method '" + std::string(bad) + "'"), std::string::npos) << what;
      for (const auto& m : available_methods())
        EXPECT_NE(what.find(std::string(m.name)), std::string::npos) << what;
    }
  }
}

TEST(Estimate, RobustInputNormalsAreThoseOfTheRobustPasses) {
  // A baseline with robust_input_normals runs on robust_normals() of its normals, with the
  // robust options' refine_normals passes; with 0 passes, or without the flag, on its normals.
  const auto g = test::make(AnalyticSurface::torus, Tessellation::irregular, 2000, 0.05);
  const MeshTopology topo(g.mesh);
  const auto max = test::max_normals(g.mesh, topo);
  EstimateOptions o;
  o.method = Method::rusinkiewicz;
  o.normals.method = NormalMethod::max1999;
  o.robust_input_normals = true;
  o.robust.refine_normals = 1;
  const auto refined = robust_normals(g.mesh, &topo, max, o.robust);
  test::expect_identical_fields(estimate_curvature(g.mesh, o),
                                rusinkiewicz_curvature(g.mesh, topo, refined));
  const auto plain = rusinkiewicz_curvature(g.mesh, topo, max);
  o.robust.refine_normals = 0;
  test::expect_identical_fields(estimate_curvature(g.mesh, o), plain);
  o.robust.refine_normals = 1;
  o.robust_input_normals = false;
  test::expect_identical_fields(estimate_curvature(g.mesh, o), plain);
}

}  // namespace
}  // namespace curv
