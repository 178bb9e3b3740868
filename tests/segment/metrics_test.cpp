// The Princeton Segmentation Benchmark metrics against hand-computed values and against the
// reference values computed with the benchmark's own formulas (../shared/data/README.md).
#include "support/test_support.h"

#include "curv/core/error.h"
#include "curv/io/read.h"
#include "curv/segment/metrics.h"
#include "curv/segment/seg_file.h"

#include <gtest/gtest.h>

#include <cmath>

namespace curv::test {
namespace {

using segment::score_segmentation;

// A unit square cut by its diagonals into four triangles of area 1/4.
Surface square() {
  return read_surface_from_memory(
      "sq.off",
      "OFF\n5 4 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 0\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n");
}

TEST(SegMetrics, HandComputedSquare) {
  const Surface m = square();
  const auto s = score_segmentation(m, {0, 0, 1, 1}, {0, 0, 0, 1});
  // Face pairs: 3 of 6 disagree (1 - RI = 0.5 over pairs); the benchmark divides
  // sum a^2 + sum b^2 - 2 sum n^2 = 6 by (n - 1)^2 = 9.
  EXPECT_DOUBLE_EQ(s.rand_index_error, 6.0 / 9.0);
  EXPECT_DOUBLE_EQ(s.missing_rate, 0.25);
  EXPECT_DOUBLE_EQ(s.false_alarm_rate, 0.25);
  EXPECT_DOUBLE_EQ(s.hamming, 0.25);
  EXPECT_DOUBLE_EQ(s.gce, 0.25);
  EXPECT_DOUBLE_EQ(s.lce, 0.125);
  EXPECT_GT(s.cut_discrepancy, 0.0);
  EXPECT_EQ(s.segments, 2);
  EXPECT_EQ(s.reference_segments, 2);
  // Swapping the roles swaps Rm and Rf, keeps the symmetric ones.
  const auto t = score_segmentation(m, {0, 0, 0, 1}, {0, 0, 1, 1});
  EXPECT_DOUBLE_EQ(t.rand_index_error, s.rand_index_error);
  EXPECT_DOUBLE_EQ(t.missing_rate, s.false_alarm_rate);
  EXPECT_DOUBLE_EQ(t.gce, s.gce);
  EXPECT_DOUBLE_EQ(t.cut_discrepancy, s.cut_discrepancy);
}

TEST(SegMetrics, IdenticalIsZeroAndLabelNamesDoNotMatter) {
  const Surface m = square();
  const auto s = score_segmentation(m, {5, 5, 9, 2}, {0, 0, 1, 7});
  EXPECT_EQ(s.rand_index_error, 0.0);
  EXPECT_EQ(s.hamming, 0.0);
  EXPECT_EQ(s.gce, 0.0);
  EXPECT_EQ(s.lce, 0.0);
  EXPECT_EQ(s.cut_discrepancy, 0.0);
  // One segment against a split: no cut on one side, CD undefined; Rm = 0 (a refinement).
  const auto one = score_segmentation(m, {0, 0, 0, 0}, {0, 0, 1, 1});
  EXPECT_TRUE(std::isnan(one.cut_discrepancy));
  EXPECT_EQ(one.missing_rate, 0.0);
  EXPECT_DOUBLE_EQ(one.false_alarm_rate, 0.5);
  EXPECT_THROW(score_segmentation(m, {0, 0, 0}, {0, 0, 1, 1}), UsageError);
  EXPECT_THROW(score_segmentation(m, {0, 0, -1, 0}, {0, 0, 1, 1}), UsageError);
}

TEST(SegMetrics, MeanOverReferences) {
  const Surface m = square();
  const auto a = score_segmentation(m, {0, 0, 1, 1}, {0, 0, 0, 1});
  const auto b = score_segmentation(m, {0, 0, 1, 1}, {0, 0, 0, 0});
  const auto mean = segment::mean_scores({a, b});
  EXPECT_DOUBLE_EQ(mean.rand_index_error, 0.5 * (a.rand_index_error + b.rand_index_error));
  EXPECT_DOUBLE_EQ(mean.hamming, 0.5 * (a.hamming + b.hamming));
  EXPECT_DOUBLE_EQ(mean.cut_discrepancy, a.cut_discrepancy);  // b has none
}

// The reference values of the data README, to the printed digits.
TEST(SegMetrics, PrincetonReferenceValues) {
  CURV_REQUIRE_SHARED_DATA();
  struct Row {
    const char* id;
    double ri, hd, rm, rf;
  };
  const Row rows[] = {
      {"1", 0.0613007, 0.12403, 0.0805103, 0.167551},
      {"321", 0.000400133, 0.000128837, 0.000128837, 0.000128837},
      {"341", 0.0316314, 0.0198036, 0.0396072, 0.0},
  };
  for (const Row& r : rows) {
    const auto dir = shared_data_dir() / "psb" / r.id;
    const Surface mesh = read_surface((dir / (std::string(r.id) + ".off")).string());
    const int n = mesh.input_face_count;
    const auto s0 = segment::read_seg((dir / (std::string(r.id) + "_0.seg")).string(), n);
    const auto s1 = segment::read_seg((dir / (std::string(r.id) + "_1.seg")).string(), n);
    const auto s = score_segmentation(mesh, s0, s1);
    // Six significant digits: half a unit of the last printed digit.
    auto tol = [](double v) {
      return v == 0.0 ? 1e-12 : 0.5 * std::pow(10.0, std::floor(std::log10(v)) - 5);
    };
    EXPECT_NEAR(s.rand_index_error, r.ri, tol(r.ri)) << r.id;
    EXPECT_NEAR(s.hamming, r.hd, tol(r.hd)) << r.id;
    EXPECT_NEAR(s.missing_rate, r.rm, tol(r.rm)) << r.id;
    EXPECT_NEAR(s.false_alarm_rate, r.rf, r.rf == 0.0 ? 1e-12 : tol(r.rf)) << r.id;
  }
}

}  // namespace
}  // namespace curv::test
