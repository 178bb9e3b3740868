#include "curv/core/topology.h"

#include "curv/core/error.h"
#include "curv/core/huge_page_hint.h"
#include "curv/core/union_find.h"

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
void build_edges(const Surface& mesh, const std::vector<int>& vf_offset, const std::vector<int>& vf,
                 std::vector<std::array<int, 3>>* face_edges, std::vector<Edge>& edges) {
  struct HalfEdge {
    int b, face, corner;
  };
  {
    // At most three edges per face; untouched capacity costs no memory.
    const size_t cap = 3 * static_cast<size_t>(mesh.num_faces()) + 1;
    edges.reserve(cap);
    advise_huge(edges.data(), cap * sizeof(Edge));
  }
  std::vector<HalfEdge> half;
  for (int a = 0; a < mesh.num_vertices(); ++a) {
    half.clear();
    for (int k = vf_offset[a]; k < vf_offset[a + 1]; ++k) {
      const int fi = vf[k];
      const auto& f = mesh.faces[fi];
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
        if (e.face_count == 0) e.f0 = it->face;
        else if (e.face_count == 1) e.f1 = it->face;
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

}  // namespace

MeshTopology::MeshTopology(const Surface& mesh, Keep keep) {
  if (!mesh.is_mesh()) throw UsageError("mesh connectivity requested for a point cloud");
  const int nv = mesh.num_vertices();
  const int nf = mesh.num_faces();

  build_vertex_faces(mesh, vf_offset_, vf_);
  degenerate_faces_ = count_degenerate_faces(mesh);
  // Keep::vertex_faces frees the face edges and the vertex neighbours at the end, and no count
  // uses them: they are not built.
  const bool all = keep == Keep::all;
  if (all) assign_huge(fe_, static_cast<size_t>(nf), std::array<int, 3>{-1, -1, -1});
  build_edges(mesh, vf_offset_, vf_, all ? &fe_ : nullptr, edges_);
  build_vertex_edges(nv, edges_, all ? &vv_ : nullptr, vv_offset_, ve_);

  // Boundary and non-manifold edges flag their vertices.
  boundary_vertex_.assign(nv, 0);
  nonmanifold_vertex_.assign(nv, 0);
  for (const auto& e : edges_) {
    if (e.face_count == 1) {
      ++boundary_edges_;
      boundary_vertex_[e.v0] = boundary_vertex_[e.v1] = 1;
    } else if (e.face_count > 2) {
      ++nonmanifold_edges_;
      nonmanifold_vertex_[e.v0] = nonmanifold_vertex_[e.v1] = 1;
    }
  }
  // So does a vertex whose faces form more than one fan.
  detail::UnionFind fans;
  for (int v = 0; v < nv; ++v) {
    if (vertex_faces(v).empty()) {
      ++unreferenced_;
      continue;
    }
    if (nonmanifold_vertex_[v]) continue;
    if (several_fans(vertex_faces(v), vertex_edges(v), edges_, fans)) nonmanifold_vertex_[v] = 1;
  }
  for (int v = 0; v < nv; ++v) nonmanifold_vertices_ += nonmanifold_vertex_[v];
  num_edges_ = static_cast<int>(edges_.size());
  if (!all) {
    has_edges_ = false;
    std::vector<int>().swap(vv_offset_);  // vv_ and fe_ were never built
    std::vector<int>().swap(ve_);
    std::vector<Edge>().swap(edges_);
  }
}

int MeshTopology::find_edge(int a, int b) const {
  auto nb = vertex_neighbors(a);
  auto it = std::lower_bound(nb.begin(), nb.end(), b);
  if (it == nb.end() || *it != b) return -1;
  return vertex_edges(a)[it - nb.begin()];
}

}  // namespace curv
