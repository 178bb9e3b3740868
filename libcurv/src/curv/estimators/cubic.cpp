#include "curv/estimators/cubic.h"

#include "curv/core/error.h"
#include "curv/core/tensor_frames.h"
#include "curv/core/workspace_pool.h"
#include "curv/neighborhoods/neighborhoods.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

namespace curv {

namespace {

// Neighbours a mesh fit takes at most: the 2-ring of an ordinary vertex holds ~18, but around a
// hub (a fan-triangulated polygon of 200,000 corners) every 2-ring is the whole polygon, which
// made cubic quadratic (84 s on a 30,000-fan cap). The search stops there (k_ring max_points)
// and the vertex is `truncated`.
constexpr std::size_t kMaxRingPoints = 256;

// Per-thread scratch, handed to one chunk of vertices at a time (at most one per concurrently
// running thread is created). Every query leaves it as it found it (the ring marks all zero), so
// results never depend on which workspace a chunk gets.
struct Workspace {
  std::vector<int> ring;
  std::vector<int> ring_mark;
  std::vector<Neighbor> knn;
  std::vector<double> alignment;
};

// Below this ratio of the smallest to the largest eigenvalue of the 7x7 normal equations
// (1 / cond(A^T A)) the fit is refused.
constexpr double kMinEigenRatio = 1e-10;
// Below this median |n_j . n_c| of the neighbour normals, c's normal is taken as wrong.
constexpr double kMinMedianNormalZ = 0.5;

using Vec7 = Eigen::Matrix<double, 7, 1>;
using Mat7 = Eigen::Matrix<double, 7, 7>;

}  // namespace

CurvatureField cubic_curvature(const Surface& surface, const MeshTopology* topology,
                               const std::vector<Vec3>& normals, const CubicOptions& options,
                               const RunOptions& run) {
  const int nv = surface.num_vertices();
  const bool mesh = surface.is_mesh();
  if (static_cast<int>(normals.size()) != nv)
    throw UsageError("cubic: one normal per vertex is required");
  if (mesh && topology == nullptr) throw UsageError("cubic: a mesh needs its topology");
  if (mesh && topology->num_vertices() != nv)
    throw UsageError("cubic: the topology was built for another mesh");
  if (options.rings < 1) throw UsageError("cubic: rings must be >= 1");
  if (options.k < 3) throw UsageError("cubic: k must be >= 3");
  if (!(options.min_normal_z >= 0.0 && options.min_normal_z < 1.0))
    throw UsageError("cubic: min_normal_z must be in [0, 1)");

  std::optional<PointIndex> index;
  if (!mesh) index.emplace(surface.positions);
  const auto& pos = surface.positions;

  CurvatureField field;
  field.vertices.resize(nv);
  field.has_derivatives = run.derivatives;
  detail::WorkspacePool<Workspace> pool([] { return std::make_unique<Workspace>(); });

  parallel_for(
      nv, run.threads, 512,
      [&](int begin, int end) {
        std::unique_ptr<Workspace> ws = pool.acquire();
        for (int c = begin; c < end; ++c) {
          VertexCurvature& out = field.vertices[c];
          if (mesh && !topology->is_referenced(c)) {
            out.status = VertexStatus::unreferenced;
            continue;
          }
          const double nn = normals[c].norm();
          if (!(nn > 0.5) || !std::isfinite(nn)) {
            out.status = VertexStatus::degenerate;
            continue;
          }
          const Vec3 n = normals[c] / nn;
          out.normal = n;

          // Neighbour indices into ws->ring.
          ws->ring.clear();
          bool cut = false;
          if (mesh) {
            cut = k_ring(*topology, c, options.rings, ws->ring, ws->ring_mark, kMaxRingPoints);
          } else {
            index->knn_of(c, options.k, ws->knn);
            for (const Neighbor& nb : ws->knn) ws->ring.push_back(nb.index);
          }
          if (ws->ring.size() < 3) {
            out.status = VertexStatus::too_few_samples;
            continue;
          }

          Vec3 u, v;
          tangent_frame(n, u, v);
          const Vec3& pc = pos[c];
          double s2 = 0.0;
          ws->alignment.clear();
          for (int j : ws->ring) {
            const Vec3 d = pos[j] - pc;
            s2 += d.dot(u) * d.dot(u) + d.dot(v) * d.dot(v);
            const double len = normals[j].norm();
            ws->alignment.push_back(len > 0.0 ? std::abs(normals[j].dot(n)) / len : 0.0);
          }
          const double s = std::sqrt(s2 / static_cast<double>(ws->ring.size()));
          if (!(s > 0.0) || !std::isfinite(s)) {
            out.status = VertexStatus::degenerate;
            continue;
          }
          // c's normal must agree with its neighbourhood for the height field to be a graph.
          const auto mid =
              ws->alignment.begin() + static_cast<std::ptrdiff_t>(ws->alignment.size() / 2);
          std::nth_element(ws->alignment.begin(), mid, ws->alignment.end());
          if (!(*mid >= kMinMedianNormalZ)) {
            out.status = VertexStatus::degenerate;
            continue;
          }

          // Unknowns (A s, B s, C s, D s^2, E s^2, F s^2, G s^2); rows in x' = x / s, y' = y / s.
          Mat7 ata = Mat7::Zero();
          Vec7 atb = Vec7::Zero();
          int rows = 0;
          const auto add_row = [&](const Vec7& r, double b) {
            ata.selfadjointView<Eigen::Lower>().rankUpdate(r);
            atb += b * r;
            ++rows;
          };
          for (int j : ws->ring) {
            const Vec3 d = pos[j] - pc;
            const double x = d.dot(u) / s, y = d.dot(v) / s, z = d.dot(n) / s;
            Vec7 r;
            r << 0.5 * x * x, x * y, 0.5 * y * y, x * x * x, x * x * y, x * y * y, y * y * y;
            add_row(r, z);
            const Vec3& nj = normals[j];
            const double nx = nj.dot(u), ny = nj.dot(v), nz = nj.dot(n);
            const double len = nj.norm();
            if (!(len > 0.0) || !(std::abs(nz) >= options.min_normal_z * len)) continue;
            r << x, y, 0.0, 3.0 * x * x, 2.0 * x * y, y * y, 0.0;
            add_row(r, -nx / nz);
            r << 0.0, x, y, 0.0, x * x, 2.0 * x * y, 3.0 * y * y;
            add_row(r, -ny / nz);
          }
          if (rows < 7) {
            out.status = VertexStatus::too_few_samples;
            continue;
          }
          if (!ata.allFinite() || !atb.allFinite()) {
            out.status = VertexStatus::degenerate;
            continue;
          }
          // Eigen-decomposition of the normal equations: an exact condition number, and a solve
          // that never divides by a vanishing pivot.
          const Eigen::SelfAdjointEigenSolver<Mat7> es(ata);  // reads the lower triangle
          if (es.info() != Eigen::Success) {
            out.status = VertexStatus::ill_conditioned;
            continue;
          }
          const Vec7& lambda = es.eigenvalues();  // increasing
          if (!(lambda(6) > 0.0) || !(lambda(0) > kMinEigenRatio * lambda(6))) {
            out.status = VertexStatus::ill_conditioned;
            continue;
          }
          const Vec7 x =
              es.eigenvectors() * (es.eigenvectors().transpose() * atb).cwiseQuotient(lambda);
          if (!x.allFinite()) {
            out.status = VertexStatus::ill_conditioned;
            continue;
          }
          const double A = x(0) / s, B = x(1) / s, C = x(2) / s;
          set_principal_from_tensor(-A, -B, -C, u, v, n, out);
          if (run.derivatives) {
            const double s_2 = s * s;
            const Tensor3 cuv{-6.0 * x(3) / s_2, -2.0 * x(4) / s_2, -2.0 * x(5) / s_2,
                              -6.0 * x(6) / s_2};
            out.dcurv = rotate_tensor(cuv, out.d1.dot(u), out.d1.dot(v));
          }
          out.status = cut ? VertexStatus::truncated : VertexStatus::ok;
        }
        pool.release(std::move(ws));
      },
      run.progress);
  return field;
}

}  // namespace curv
