#include "curv/eval/compare.h"
#include "curv/core/error.h"

#include <gtest/gtest.h>

namespace curv {
namespace {

CurvatureField field_of(const std::vector<double>& k1, const std::vector<double>& k2) {
  CurvatureField f;
  for (size_t i = 0; i < k1.size(); ++i) {
    VertexCurvature v;
    v.k1 = k1[i];
    v.k2 = k2[i];
    f.vertices.push_back(v);
  }
  return f;
}

TEST(Compare, SpearmanKnownValues) {
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0);
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {1, 8, 27, 64}), 1.0);  // monotone, not linear
  EXPECT_DOUBLE_EQ(spearman({1, 1, 1}, {1, 2, 3}), 0.0);          // constant sample
  // Ties get average ranks: x ranks (0.5, 0.5, 2), y ranks (0, 1, 2) -> r = sqrt(3)/2.
  EXPECT_NEAR(spearman({5, 5, 9}, {1, 2, 3}), std::sqrt(3.0) / 2.0, 1e-15);
}

TEST(Compare, DiffersFractionAndPercentiles) {
  // Reference: k1 = 1 everywhere; the other method is off by 0.5 on 1 vertex of 4.
  const auto ref = field_of({1, 1, 1, 1}, {0, 0, 0, 0});
  const auto other = field_of({1, 1, 1, 1.5}, {0, 0, 0, 0});
  const auto c = compare_fields({"ref", "other"}, {ref, other}, {1.0, 2.0});
  EXPECT_DOUBLE_EQ(c.threshold_value, 0.25);  // 0.25 x p95 of |k_ref| = 0.25 x 1
  EXPECT_DOUBLE_EQ(c.methods[0].differs_fraction, 0.0);
  EXPECT_DOUBLE_EQ(c.methods[1].differs_fraction, 0.25);
  EXPECT_DOUBLE_EQ(c.methods[1].k1.percentile[3], 1.0);  // median
  EXPECT_DOUBLE_EQ(c.methods[1].k1.mean, 1.125);
  EXPECT_EQ(c.methods[1].estimated, 4);
  EXPECT_THROW(compare_fields({"a"}, {ref, other}, {1.0, 2.0}), UsageError);
}

TEST(Compare, VerticesWithoutEstimateAreLeftOut) {
  auto a = field_of({1, 2, 3}, {0, 0, 0});
  auto b = field_of({1, 2, 100}, {0, 0, 0});
  b.vertices[2].status = VertexStatus::too_few_samples;
  const auto c = compare_fields({"a", "b"}, {a, b}, {0, 0});
  EXPECT_EQ(c.methods[1].estimated, 2);
  EXPECT_DOUBLE_EQ(c.methods[1].differs_fraction, 0.0);
  EXPECT_DOUBLE_EQ(c.rank_correlation[0][1], 1.0);
}

}  // namespace
}  // namespace curv
