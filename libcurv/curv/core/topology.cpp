#include "curv/core/topology.h"

#include "curv/core/error.h"
#include "curv/core/huge_pages.h"

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace curv {

namespace {

using detail::advise_huge;
using detail::assign_huge;

// Union-find over the faces around one vertex, to tell one fan from several.
int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}
}  // namespace

MeshTopology::MeshTopology(const Surface& mesh, Keep keep) {
  if (!mesh.is_mesh()) throw UsageError("mesh connectivity requested for a point cloud");
  const int nv = mesh.num_vertices();
  const int nf = mesh.num_faces();

  // vertex -> faces (CSR)
  vf_offset_.assign(nv + 1, 0);
  for (const auto& f : mesh.faces)
    for (int i = 0; i < 3; ++i) ++vf_offset_[f[i] + 1];
  std::partial_sum(vf_offset_.begin(), vf_offset_.end(), vf_offset_.begin());
  assign_huge(vf_, static_cast<size_t>(vf_offset_.back()), 0);
  {
    std::vector<int> fill(vf_offset_.begin(), vf_offset_.end() - 1);
    for (int fi = 0; fi < nf; ++fi) {
      const auto& f = mesh.faces[fi];
      for (int i = 0; i < 3; ++i) {
        // A degenerate face lists a vertex twice; record it once.
        if (i > 0 && f[i] == f[0]) continue;
        if (i > 1 && f[i] == f[1]) continue;
        vf_[fill[f[i]]++] = fi;
      }
    }
    // Compact away the slots left by degenerate faces.
    std::vector<int> compact_offset(nv + 1, 0);
    int w = 0;
    for (int v = 0; v < nv; ++v) {
      compact_offset[v] = w;
      for (int k = vf_offset_[v]; k < fill[v]; ++k) vf_[w++] = vf_[k];
    }
    compact_offset[nv] = w;
    vf_.resize(w);
    vf_offset_ = std::move(compact_offset);
  }

  // Unique edges, ordered by (v0, v1). The half-edges whose smaller end is a (the edge opposite
  // each corner of a's faces, degenerate corners excluded) are collected per vertex from the
  // vertex -> face lists and sorted by (other end, face): no mesh-sized half-edge array.
  struct HalfEdge {
    int b, face, corner;
  };
  for (int fi = 0; fi < nf; ++fi) {
    const auto& f = mesh.faces[fi];
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) ++degenerate_faces_;
  }
  // Keep::vertex_faces frees the face edges and the vertex neighbours at the end, and no count
  // uses them: they are not built.
  const bool all = keep == Keep::all;
  if (all) assign_huge(fe_, static_cast<size_t>(nf), std::array<int, 3>{-1, -1, -1});
  {
    // At most three edges per face; untouched capacity costs no memory.
    const size_t cap = 3 * static_cast<size_t>(nf) + 1;
    edges_.reserve(cap);
    advise_huge(edges_.data(), cap * sizeof(Edge));
  }
  std::vector<HalfEdge> half;
  for (int a = 0; a < nv; ++a) {
    half.clear();
    for (int k = vf_offset_[a]; k < vf_offset_[a + 1]; ++k) {
      const int fi = vf_[k];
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
        if (all) fe_[it->face][it->corner] = static_cast<int>(edges_.size());
      }
      edges_.push_back(e);
    }
  }

  // vertex -> neighbours and edges (CSR). Filling in edge order (sorted by (v0, v1)) lists for
  // each v first its smaller neighbours ascending, then its larger ones ascending: sorted.
  vv_offset_.assign(nv + 1, 0);
  for (const auto& e : edges_) {
    ++vv_offset_[e.v0 + 1];
    ++vv_offset_[e.v1 + 1];
  }
  std::partial_sum(vv_offset_.begin(), vv_offset_.end(), vv_offset_.begin());
  if (all) assign_huge(vv_, static_cast<size_t>(vv_offset_.back()), 0);
  assign_huge(ve_, static_cast<size_t>(vv_offset_.back()), 0);
  {
    std::vector<int> fill(vv_offset_.begin(), vv_offset_.end() - 1);
    for (int ei = 0; ei < static_cast<int>(edges_.size()); ++ei) {
      const auto& e = edges_[ei];
      if (all) {
        vv_[fill[e.v0]] = e.v1;
        vv_[fill[e.v1]] = e.v0;
      }
      ve_[fill[e.v0]++] = ei;
      ve_[fill[e.v1]++] = ei;
    }
  }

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

  // A vertex is non-manifold when its faces form more than one fan (connected through shared
  // edges incident to the vertex).
  std::vector<int> parent;
  for (int v = 0; v < nv; ++v) {
    auto faces = vertex_faces(v);
    if (faces.empty()) {
      ++unreferenced_;
      continue;
    }
    if (nonmanifold_vertex_[v]) continue;
    parent.resize(faces.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto local = [&](int f) {
      return static_cast<int>(std::lower_bound(faces.begin(), faces.end(), f) - faces.begin());
    };
    for (int ei : vertex_edges(v)) {
      const auto& e = edges_[ei];
      if (e.face_count == 2) {
        int a = find_root(parent, local(e.f0)), b = find_root(parent, local(e.f1));
        if (a != b) parent[a] = b;
      }
    }
    int roots = 0;
    for (size_t i = 0; i < faces.size(); ++i)
      if (find_root(parent, static_cast<int>(i)) == static_cast<int>(i)) ++roots;
    if (roots > 1) nonmanifold_vertex_[v] = 1;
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
