#include "curv/core/topology.h"

#include "curv/core/error.h"
#include "curv/core/huge_page_hint.h"
#include "curv/core/topology_access.h"
#include "curv/core/union_find.h"
#include "curv/core/validate.h"

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace curv {

namespace {

using detail::advise_huge;
using detail::assign_huge;

//! vertex -> faces in CSR form: the faces of v are faces[offset[v] .. offset[v + 1]), in
//! increasing face index. A degenerate face lists a vertex twice; it is recorded once.
void build_vertex_faces(const Surface& mesh, std::vector<int>& offset, std::vector<int>& faces) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  offset.assign(nv + 1, 0);
  for (const auto& f : mesh.faces)
    for (int i = 0; i < 3; ++i) ++offset[f[i] + 1];
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  assign_huge(faces, static_cast<size_t>(offset.back()), 0);
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (int fi = 0; fi < nf; ++fi) {
    const auto& f = mesh.faces[fi];
    for (int i = 0; i < 3; ++i) {
      if (i > 0 && f[i] == f[0]) continue;
      if (i > 1 && f[i] == f[1]) continue;
      faces[fill[f[i]]++] = fi;
    }
  }
  // Compact away the slots left by degenerate faces.
  std::vector<int> compact_offset(nv + 1, 0);
  int w = 0;
  for (int v = 0; v < nv; ++v) {
    compact_offset[v] = w;
    for (int k = offset[v]; k < fill[v]; ++k) faces[w++] = faces[k];
  }
  compact_offset[nv] = w;
  faces.resize(w);
  offset = std::move(compact_offset);
}

//! Faces whose three indices are not distinct.
int count_degenerate_faces(const Surface& mesh) {
  int n = 0;
  for (const auto& f : mesh.faces)
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) ++n;
  return n;
}

//! The unique edges, ordered by (v0, v1), from the vertex -> face lists. The half-edges whose
//! smaller end is a (the edge opposite each corner of a's faces, degenerate corners excluded) are
//! collected per vertex and sorted by (other end, face): no mesh-sized half-edge array. With
//! `face_edges` (nf entries of -1) also the edge opposite each corner of each face.
void build_edges(std::span<const std::array<int, 3>> faces, const std::vector<int>& vf_offset,
                 const std::vector<int>& vf, std::vector<std::array<int, 3>>* face_edges,
                 std::vector<Edge>& edges) {
  struct HalfEdge {
    int b, face, corner;
  };
  {
    // At most three edges per face; untouched capacity costs no memory.
    const size_t cap = 3 * faces.size() + 1;
    edges.reserve(cap);
    advise_huge(edges.data(), cap * sizeof(Edge));
  }
  std::vector<HalfEdge> half;
  const int nv = static_cast<int>(vf_offset.size()) - 1;
  for (int a = 0; a < nv; ++a) {
    half.clear();
    for (int k = vf_offset[a]; k < vf_offset[a + 1]; ++k) {
      const int fi = vf[k];
      const auto& f = faces[fi];
      for (int i = 0; i < 3; ++i) {
        const int x = f[(i + 1) % 3], y = f[(i + 2) % 3];  // edge opposite corner i
        if (x != y && std::min(x, y) == a) half.push_back({std::max(x, y), fi, i});
      }
    }
    std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
      return x.b != y.b ? x.b < y.b : x.face < y.face;
    });
    for (auto it = half.begin(); it != half.end();) {
      Edge e;
      e.v0 = a;
      e.v1 = it->b;
      for (; it != half.end() && it->b == e.v1; ++it) {
        if (e.face_count == 0)
          e.f0 = it->face;
        else if (e.face_count == 1)
          e.f1 = it->face;
        ++e.face_count;
        if (face_edges) (*face_edges)[it->face][it->corner] = static_cast<int>(edges.size());
      }
      edges.push_back(e);
    }
  }
}

//! vertex -> edges in CSR form (offset, vertex_edges) and, with `neighbours`, the vertex ->
//! neighbour lists parallel to it. Filling in edge order (sorted by (v0, v1)) lists for each v
//! first its smaller neighbours ascending, then its larger ones ascending: sorted.
void build_vertex_edges(int nv, const std::vector<Edge>& edges, std::vector<int>* neighbours,
                        std::vector<int>& offset, std::vector<int>& vertex_edges) {
  offset.assign(nv + 1, 0);
  for (const auto& e : edges) {
    ++offset[e.v0 + 1];
    ++offset[e.v1 + 1];
  }
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  if (neighbours) assign_huge(*neighbours, static_cast<size_t>(offset.back()), 0);
  assign_huge(vertex_edges, static_cast<size_t>(offset.back()), 0);
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (int ei = 0; ei < static_cast<int>(edges.size()); ++ei) {
    const auto& e = edges[ei];
    if (neighbours) {
      (*neighbours)[fill[e.v0]] = e.v1;
      (*neighbours)[fill[e.v1]] = e.v0;
    }
    vertex_edges[fill[e.v0]++] = ei;
    vertex_edges[fill[e.v1]++] = ei;
  }
}

//! Whether the faces around a vertex (`faces`, sorted, at least one) form more than one fan:
//! sets of faces connected through the manifold edges `vertex_edges` incident to the vertex.
//! `fans` (a union-find over the faces' places in `faces`) is scratch.
bool several_fans(std::span<const int> faces, std::span<const int> vertex_edges,
                  const std::vector<Edge>& edges, detail::UnionFind& fans) {
  fans.reset(static_cast<int>(faces.size()));
  auto local = [&](int f) {
    return static_cast<int>(std::lower_bound(faces.begin(), faces.end(), f) - faces.begin());
  };
  for (int ei : vertex_edges) {
    const auto& e = edges[ei];
    if (e.face_count == 2) {
      fans.unite(local(e.f0), local(e.f1));
    }
  }
  int roots = 0;
  for (size_t i = 0; i < faces.size(); ++i)
    if (fans.find(static_cast<int>(i)) == static_cast<int>(i)) ++roots;
  return roots > 1;
}

//! Per face, its corners as positions among its distinct vertices in increasing order (two bits
//! each; see MeshTopology::corners_).
unsigned char corner_code(const std::array<int, 3>& f) {
  unsigned char code = 0;
  for (int i = 0; i < 3; ++i) {
    int rank = 0;  // distinct values of f below f[i]
    for (int j = 0; j < 3; ++j) {
      bool first = true;  // f[j] not seen at an earlier position
      for (int k = 0; k < j; ++k) first = first && f[k] != f[j];
      if (first && f[j] < f[i]) ++rank;
    }
    code = static_cast<unsigned char>(code | (rank << (2 * i)));
  }
  return code;
}

}  // namespace

MeshTopology::MeshTopology(const Surface& mesh) : lazy_(std::make_unique<Lazy>()) {
  if (!mesh.is_mesh()) throw UsageError("mesh connectivity requested for a point cloud");
  detail::check_face_indices(mesh);  // a caller-built mesh may hold any index
  build_vertex_faces(mesh, vf_offset_, vf_);
  degenerate_faces_ = count_degenerate_faces(mesh);
  for (int v = 0; v < num_vertices(); ++v) unreferenced_ += is_referenced(v) ? 0 : 1;
  corners_.resize(mesh.faces.size());
  for (size_t f = 0; f < corners_.size(); ++f) corners_[f] = corner_code(mesh.faces[f]);
}

MeshTopology::MeshTopology(const MeshTopology& other)
    : vf_offset_(other.vf_offset_),
      vf_(other.vf_),
      corners_(other.corners_),
      unreferenced_(other.unreferenced_),
      degenerate_faces_(other.degenerate_faces_),
      lazy_(std::make_unique<Lazy>()) {
  if (!other.lazy_) return;
  const std::lock_guard<std::mutex> lock(other.lazy_->mutex);
  lazy_->edges = other.lazy_->edges;
  lazy_->flags = other.lazy_->flags;
  lazy_->edges_ready.store(other.lazy_->edges_ready.load());
  lazy_->flags_ready.store(other.lazy_->flags_ready.load());
}

MeshTopology::MeshTopology(MeshTopology&& other) noexcept = default;

MeshTopology& MeshTopology::operator=(const MeshTopology& other) {
  if (this != &other) *this = MeshTopology(other);
  return *this;
}

MeshTopology& MeshTopology::operator=(MeshTopology&& other) noexcept = default;

MeshTopology::~MeshTopology() = default;

std::vector<std::array<int, 3>> MeshTopology::faces() const {
  // Each face's distinct vertices in increasing order: the vertices are visited in increasing
  // order, and a face is listed once per distinct vertex.
  const size_t nf = corners_.size();
  std::vector<std::array<int, 3>> distinct;
  std::vector<unsigned char> count(nf, 0);
  detail::resize_huge(distinct, nf);
  for (int v = 0; v < num_vertices(); ++v)
    for (int f : vertex_faces(v)) distinct[f][count[f]++] = v;
  for (size_t f = 0; f < nf; ++f) {
    const std::array<int, 3> d = distinct[f];
    for (int i = 0; i < 3; ++i) distinct[f][i] = d[(corners_[f] >> (2 * i)) & 3];
  }
  return distinct;
}

void MeshTopology::set_flags(const std::vector<Edge>& edges, std::span<const int> ve_offset,
                             std::span<const int> ve) const {
  const int nv = num_vertices();
  Flags& fl = lazy_->flags;
  fl.boundary_vertex.assign(static_cast<size_t>(nv), 0);
  fl.nonmanifold_vertex.assign(static_cast<size_t>(nv), 0);
  fl.num_edges = static_cast<int>(edges.size());
  // Boundary and non-manifold edges flag their vertices.
  for (const auto& e : edges) {
    if (e.face_count == 1) {
      ++fl.boundary_edges;
      fl.boundary_vertex[e.v0] = fl.boundary_vertex[e.v1] = 1;
    } else if (e.face_count > 2) {
      ++fl.nonmanifold_edges;
      fl.nonmanifold_vertex[e.v0] = fl.nonmanifold_vertex[e.v1] = 1;
    }
  }
  // So does a vertex whose faces form more than one fan.
  detail::UnionFind fans;
  for (int v = 0; v < nv; ++v) {
    if (!is_referenced(v) || fl.nonmanifold_vertex[v]) continue;
    const auto incident = ve.subspan(ve_offset[v], ve_offset[v + 1] - ve_offset[v]);
    if (several_fans(vertex_faces(v), incident, edges, fans)) fl.nonmanifold_vertex[v] = 1;
  }
  for (int v = 0; v < nv; ++v) fl.nonmanifold_vertices += fl.nonmanifold_vertex[v];
  lazy_->flags_ready.store(true, std::memory_order_release);
}

void MeshTopology::build_edge_data() const {
  const std::lock_guard<std::mutex> lock(lazy_->mutex);
  if (lazy_->edges_ready.load(std::memory_order_relaxed)) return;  // built meanwhile
  EdgeData& e = lazy_->edges;
  {
    const std::vector<std::array<int, 3>> f = faces();
    assign_huge(e.fe, f.size(), std::array<int, 3>{-1, -1, -1});
    build_edges(f, vf_offset_, vf_, &e.fe, e.edges);
  }
  build_vertex_edges(num_vertices(), e.edges, &e.vv, e.vv_offset, e.ve);
  if (!lazy_->flags_ready.load(std::memory_order_relaxed)) set_flags(e.edges, e.vv_offset, e.ve);
  lazy_->edges_ready.store(true, std::memory_order_release);
}

namespace detail {

void TopologyAccess::make_flags(const MeshTopology& t, std::span<const std::array<int, 3>> faces) {
  const std::lock_guard<std::mutex> lock(t.lazy_->mutex);
  if (t.lazy_->flags_ready.load(std::memory_order_relaxed)) return;
  // The edges and the vertex -> edge lists, without the face edges and the vertex neighbours,
  // freed on return.
  std::vector<Edge> edges;
  std::vector<int> offset, vertex_edges;
  build_edges(faces, t.vf_offset_, t.vf_, nullptr, edges);
  build_vertex_edges(t.num_vertices(), edges, nullptr, offset, vertex_edges);
  t.set_flags(edges, offset, vertex_edges);
}

bool TopologyAccess::edges_built(const MeshTopology& t) {
  return t.lazy_->edges_ready.load(std::memory_order_acquire);
}

}  // namespace detail

int MeshTopology::find_edge(int a, int b) const {
  auto nb = vertex_neighbors(a);
  auto it = std::lower_bound(nb.begin(), nb.end(), b);
  if (it == nb.end() || *it != b) return -1;
  return vertex_edges(a)[it - nb.begin()];
}

}  // namespace curv
