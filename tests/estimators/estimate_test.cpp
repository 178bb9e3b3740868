// estimate_curvature's method enum: names, parsing, the table of methods.
#include "curv/core/error.h"
#include "curv/estimators/estimate.h"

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

}  // namespace
}  // namespace curv
