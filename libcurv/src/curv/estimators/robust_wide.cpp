#include "curv/estimators/robust_wide.h"

#include "curv/core/curvature.h"
#include "curv/core/huge_page_hint.h"
#include "curv/core/parallel.h"
#include "curv/core/splitmix64.h"
#include "curv/neighborhoods/neighborhoods.h"
#include "curv/neighborhoods/radius_set.h"

#include <Eigen/Dense>
#include <nanoflann.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <utility>

namespace curv::detail {
namespace {

// Points a ball is meant to hold: the coarsest level whose expected count reaches kTarget / 2
// is queried, so a wide ball holds about kTarget / 2 to kTarget points.
constexpr double kTarget = 160.0;
// Points per unit area of a triangulation whose mean 6-NN distance is h: 2 / (sqrt(3) h^2).
constexpr double kDensity = 1.1547;
constexpr int kMaxLevel = 12;
constexpr int kLeafSize = 32;    // of the kd-trees: balls of 80-160 points span several leaves
constexpr int kMinPoints = 16;   // fewer in a ball: the next finer level, else no estimate
constexpr double kRidge = 1e-9;  // x trace, added to the normal equations' diagonal
// A ball of a few of the passes' radii holds too few independent normals (the passes' own
// estimates are correlated over their radius) for the quadratic regression to beat the pass's
// normal: the step is blended in from kBlendStart to kBlendFull passes' radii.
constexpr double kBlendStart = 1.5;
constexpr double kBlendFull = 3.0;
// The bend bound (wide_normal) applies where it shrinks the ball below this share of its radius.
constexpr double kBendShrink = 0.9;

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// The highest level a point belongs to: each level keeps a point of the one below when the next
// bit of a hash of its index is set (probability 1/2, independent bits).
int level_of(int i) {
  std::uint64_t state = static_cast<std::uint64_t>(i);
  const std::uint64_t h = detail::splitmix64(state);
  int level = 0;
  while (level < kMaxLevel && ((h >> level) & 1u)) ++level;
  return level;
}

// The coarsest level whose ball of radius R around a point of spacing h is expected to hold
// kTarget / 2 points.
int level_for(double R, double h) {
  const double expected = kDensity * std::numbers::pi * (R / h) * (R / h);
  int level = 0;
  while (level < kMaxLevel && expected / std::ldexp(1.0, level + 1) >= kTarget / 2) ++level;
  return level;
}

// The points of the nested subsamples in one index array, ordered by level (highest first), so
// that each level is a prefix of it; a kd-tree over the prefix of each level some ball asks for.
struct Prefix {  // nanoflann's dataset: the points of the first n entries of the index array
  const Vec3* positions = nullptr;
  const int* ids = nullptr;
  size_t n = 0;
  size_t kdtree_get_point_count() const { return n; }
  double kdtree_get_pt(size_t i, size_t dim) const {
    return positions[ids[i]][static_cast<int>(dim)];
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};
using PrefixTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Prefix>,
                                                       Prefix, 3, std::uint32_t>;

class Levels {
 public:
  // The points with a radius and a finite position; trees for the levels marked in `used`.
  Levels(const WideNormalsInput& in, const std::vector<unsigned char>& used) {
    const auto& pos = *in.positions;
    std::vector<int> count(kMaxLevel + 2, 0);  // points per level, then the prefix offsets
    std::vector<signed char> level(pos.size(), -1);
    for (size_t i = 0; i < pos.size(); ++i)
      if ((*in.radius)[i] > 0.0f && pos[i].allFinite()) {
        level[i] = static_cast<signed char>(level_of(static_cast<int>(i)));
        ++count[kMaxLevel - level[i] + 1];
      }
    for (int l = 0; l <= kMaxLevel; ++l) count[l + 1] += count[l];  // highest level first
    ids_.resize(static_cast<size_t>(count[kMaxLevel + 1]));
    std::vector<int> next(count.begin(), count.end() - 1);
    for (size_t i = 0; i < pos.size(); ++i)  // by index within a level
      if (level[i] >= 0)
        ids_[static_cast<size_t>(next[kMaxLevel - level[i]]++)] = static_cast<int>(i);
    std::vector<int> build;  // the levels to build, largest first (level 0 holds every point)
    for (int l = 0; l <= kMaxLevel; ++l) {
      prefix_[l] = {pos.data(), ids_.data(), static_cast<size_t>(count[kMaxLevel - l + 1])};
      if (used[l] && prefix_[l].n > 0) build.push_back(l);
    }
    // Each tree is built on its own from its own prefix: the same trees for any thread count.
    parallel_for(static_cast<int>(build.size()), in.threads, 1, [&](int begin, int end) {
      for (int i = begin; i < end; ++i) {
        const int l = build[static_cast<size_t>(i)];
        trees_[l] = std::make_unique<PrefixTree>(
            3, prefix_[l], nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
      }
    });
  }
  bool built(int level) const { return trees_[level] != nullptr; }
  // The points of `level` within distance <= radius of q (true distances, the tree's order);
  // Neighbor::index is a position in the index array (id()).
  void ball(int level, const Vec3& q, double radius, std::vector<Neighbor>& out) const {
    out.clear();
    detail::InclusiveRadiusSet set(radius * radius, out);
    trees_[level]->findNeighbors(set, q.data(), nanoflann::SearchParams());
    for (auto& nb : out) nb.distance = std::sqrt(nb.distance);
  }
  int id(int j) const { return ids_[j]; }

 private:
  std::vector<int> ids_;
  std::array<Prefix, kMaxLevel + 1> prefix_;  // stable: the trees hold references to them
  std::array<std::unique_ptr<PrefixTree>, kMaxLevel + 1> trees_;
};

// The regression's rows, one entry per ball point that carries weight (structure of arrays,
// padded with zero-weight rows to a multiple of kLanes).
constexpr int kLanes = 4;
struct Scratch {
  std::vector<Neighbor> ball;
  std::vector<double> w, x, y, n0, n1, n2;
  int rows = 0;
  void clear() {
    for (auto* a : {&w, &x, &y, &n0, &n1, &n2}) a->clear();
    rows = 0;
  }
  void add(double wi, double xi, double yi, const Eigen::Vector3d& n) {
    w.push_back(wi);
    x.push_back(xi);
    y.push_back(yi);
    n0.push_back(n(0));
    n1.push_back(n(1));
    n2.push_back(n(2));
    ++rows;
  }
  void pad() {  // zero rows add exactly nothing to any sum
    while (w.size() % kLanes != 0)
      for (auto* a : {&w, &x, &y, &n0, &n1, &n2}) a->push_back(0.0);
  }
};

// The weighted least-squares sums of the rows, the normal n (in c's frame) against the quadratic
// basis f at its position: the upper triangle of X = sum w f f^T and B = sum w f n^T. Row i goes
// to partial sum i mod kLanes, each partial sum adds its rows in order, and the partial sums are
// added pairwise in a fixed order: the same arithmetic whatever the vector width the compiler
// uses for the lanes.
struct Sums {
  double xs[21] = {}, bs[18] = {};
  int rows = 0;
};

Sums accumulate(const Scratch& s) {
  double X[21][kLanes] = {}, B[18][kLanes] = {};
  const size_t n = s.w.size();
  for (size_t i = 0; i < n; i += kLanes) {
    double f[6][kLanes], wf[6][kLanes], g[3][kLanes];
    for (int l = 0; l < kLanes; ++l) {
      const double x = s.x[i + l], y = s.y[i + l];
      f[0][l] = 1.0;
      f[1][l] = x;
      f[2][l] = y;
      f[3][l] = x * x;
      f[4][l] = x * y;
      f[5][l] = y * y;
      g[0][l] = s.n0[i + l];
      g[1][l] = s.n1[i + l];
      g[2][l] = s.n2[i + l];
    }
    for (int a = 0; a < 6; ++a)
      for (int l = 0; l < kLanes; ++l) wf[a][l] = s.w[i + l] * f[a][l];
    int k = 0;
    for (int a = 0; a < 6; ++a)
      for (int b = a; b < 6; ++b, ++k)
        for (int l = 0; l < kLanes; ++l) X[k][l] += wf[a][l] * f[b][l];
    for (int a = 0; a < 6; ++a)
      for (int j = 0; j < 3; ++j)
        for (int l = 0; l < kLanes; ++l) B[3 * a + j][l] += wf[a][l] * g[j][l];
  }
  Sums out;
  for (int k = 0; k < 21; ++k) out.xs[k] = (X[k][0] + X[k][1]) + (X[k][2] + X[k][3]);
  for (int k = 0; k < 18; ++k) out.bs[k] = (B[k][0] + B[k][1]) + (B[k][2] + B[k][3]);
  out.rows = s.rows;
  return out;
}

// The 6 x 3 coefficients of the regression; false where the system is singular.
bool regress(const Sums& sums, Eigen::Matrix<double, 6, 3>& coef) {
  const double* xs = sums.xs;
  const double* bs = sums.bs;
  Mat6 X;
  Eigen::Matrix<double, 6, 3> B;
  for (int a = 0, k = 0; a < 6; ++a) {
    for (int b = a; b < 6; ++b, ++k) X(a, b) = X(b, a) = xs[k];
    for (int j = 0; j < 3; ++j) B(a, j) = bs[3 * a + j];
  }
  const double tr = X.trace();
  if (!(tr > 0.0) || !std::isfinite(tr)) return false;
  X.diagonal().array() += kRidge * tr;
  const Eigen::LLT<Mat6> llt(X);
  if (llt.info() != Eigen::Success) return false;
  coef = llt.solve(B);
  return coef.allFinite();
}

// The finest built level at or below `level` (level 0 is always built when any is).
int built_level(const Levels& levels, int level) {
  while (level > 0 && !levels.built(level)) --level;
  return level;
}

// The ball of `radius` around q in the coarsest built level meant for it that holds kMinPoints,
// else in the next finer built ones; the level used, or -1 where even the finest holds fewer.
int query(const Levels& levels, const Vec3& q, double radius, double h,
          std::vector<Neighbor>& ball) {
  for (int level = built_level(levels, level_for(radius, h));; --level) {
    if (!levels.built(level)) continue;
    levels.ball(level, q, radius, ball);
    if (static_cast<int>(ball.size()) >= kMinPoints) return level;
    if (level == 0) return -1;
  }
}

// min(radius, d(c, p) + R_p) over the ball's points with a radius of their own.
double bend_bound(const WideNormalsInput& in, const Levels& levels,
                  const std::vector<Neighbor>& ball, double radius) {
  double bound = radius;
  for (const Neighbor& q : ball) {
    const double rp = (*in.radius)[levels.id(q.index)];
    if (rp > 0.0) bound = std::min(bound, q.distance + rp);
  }
  return bound;
}

Vec3 wide_normal(const WideNormalsInput& in, const Levels& levels, int c, Scratch& s) {
  const auto& pos = *in.positions;
  const auto& nrm = *in.normals;
  const Vec3& nc = nrm[c];
  const double R = (*in.radius)[c];
  const double h = (*in.spacing)[c];
  const double inner = in.region_scale * h;  // the passes' own radius
  if (!(R > kBlendStart * inner) || !(h > 0.0) || !(nc.squaredNorm() > 0.0)) return nc;

  // The ball stops where the surface bends: it reaches no point p farther than d(c, p) + R_p, so
  // a point of a crease, a fillet or a tight bend (its own R_p small) bounds the balls of its
  // neighbours on a flat or gently curved part by their distance to it. Without this bound a
  // point a few spacings from a crease regresses across it, and CAD shapes lose their edges.
  // The bound is taken on the ball of R; where it shrinks the ball to a finer level's radius the
  // ball is queried again there (once), and then cut to the bound.
  double radius = R;
  int level = query(levels, pos[c], radius, h, s.ball);
  if (level < 0) return nc;
  double bound = bend_bound(in, levels, s.ball, radius);
  if (bound < kBendShrink * radius) {
    radius = bound;
    if (!(radius > kBlendStart * inner)) return nc;
    if (built_level(levels, level_for(radius, h)) < level) {
      level = query(levels, pos[c], radius, h, s.ball);
      if (level < 0) return nc;
      radius = std::min(radius, bend_bound(in, levels, s.ball, radius));
      if (!(radius > kBlendStart * inner)) return nc;
    }
    std::erase_if(s.ball, [&](const Neighbor& q) { return !(q.distance < radius); });
  }

  // The normals of the ball in the frame of n_c, with the kernel weight of their distance.
  Vec3 u, v;
  tangent_frame(nc, u, v);
  s.clear();
  for (const Neighbor& q : s.ball) {
    const int p = levels.id(q.index);
    const Vec3& np = nrm[p];
    if (!(np.dot(nc) > 0.0)) continue;  // the far side of a thin part, a flipped normal
    const double t = q.distance / radius;
    const double k = (1.0 - t * t) * (1.0 - t * t);
    if (!(k > 0.0)) continue;
    const Vec3 d = (pos[p] - pos[c]) / radius;
    s.add(k, d.dot(u), d.dot(v), Eigen::Vector3d(np.dot(u), np.dot(v), np.dot(nc)));
  }
  if (s.rows < kMinPoints) return nc;
  s.pad();
  const Sums sums = accumulate(s);

  Eigen::Matrix<double, 6, 3> coef;
  if (!regress(sums, coef)) return nc;
  Vec3 out = coef(0, 0) * u + coef(0, 1) * v + coef(0, 2) * nc;
  const double len = out.norm();
  if (!(len > 0.0) || !std::isfinite(len)) return nc;
  out /= len;

  // Blended in over [kBlendStart, kBlendFull] x the passes' radius, so that the normal field
  // stays continuous where the chosen radius crosses the threshold.
  const double lambda =
      std::clamp((radius / inner - kBlendStart) / (kBlendFull - kBlendStart), 0.0, 1.0);
  if (lambda >= 1.0) return out;
  const Vec3 mix = (1.0 - lambda) * nc + lambda * out;
  const double ml = mix.norm();
  return ml > 0.0 && std::isfinite(ml) ? Vec3(mix / ml) : nc;
}

}  // namespace

void wide_normals(const WideNormalsInput& in, std::vector<Vec3>& out) {
  const auto& pos = *in.positions;
  const int n = static_cast<int>(pos.size());
  // The levels some ball asks for (a finer one serves a ball that a coarse one leaves too small).
  std::vector<unsigned char> used(kMaxLevel + 1, 0);
  for (int i = 0; i < n; ++i) {
    const double R = (*in.radius)[i], h = (*in.spacing)[i];
    if (R > kBlendStart * in.region_scale * h && h > 0.0)
      for (int l = level_for(R, h); l >= 0 && !used[l]; --l) used[l] = 1;
  }
  const Levels levels(in, used);
  if (out.size() != static_cast<size_t>(n)) detail::resize_huge(out, static_cast<size_t>(n));
  parallel_for(n, in.threads, 256, [&](int begin, int end) {
    Scratch s;
    for (int c = begin; c < end; ++c) out[c] = wide_normal(in, levels, c, s);
  });
}

}  // namespace curv::detail
