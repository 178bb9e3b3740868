#include "curv/core/orientation.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace curv::detail {

namespace {

//! The one other face sharing the edge (a, b) with face f, or -1 (a boundary edge) or -2 (more
//! than one: a non-manifold edge). Intersects the sorted vertex -> face lists.
int neighbour_across(const MeshTopology& t, int f, int a, int b) {
  auto small = t.vertex_faces(a), large = t.vertex_faces(b);
  if (small.size() > large.size()) std::swap(small, large);
  // Each face of the shorter list looked up in the longer one: a fan's hub (valence 200,000)
  // costs a binary search per edge, not a walk of its whole list.
  int found = -1;
  for (const int g : small) {
    if (g == f || !std::binary_search(large.begin(), large.end(), g)) continue;
    if (found >= 0) return -2;
    found = g;
  }
  return found;
}

//! Whether face g traverses a -> b (the direction face f traverses it).
bool runs(const Face& g, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (g[k] == a && g[(k + 1) % 3] == b) return true;
  return false;
}

bool degenerate(const Face& f) { return f[0] == f[1] || f[1] == f[2] || f[0] == f[2]; }

}  // namespace

OrientationResult orient_faces(Surface& mesh, const MeshTopology& topology, bool fix) {
  OrientationResult r;
  const int m = mesh.num_faces();
  std::vector<Face>& faces = mesh.faces;
  for (int f = 0; f < m; ++f) {
    if (degenerate(faces[f])) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = faces[f][k], b = faces[f][(k + 1) % 3];
      const int g = neighbour_across(topology, f, a, b);
      if (g > f && !degenerate(faces[g]) && runs(faces[g], a, b)) ++r.inconsistent_edges;
    }
  }
  if (!fix || r.inconsistent_edges == 0) return r;

  // flip[f]: reverse face f. Breadth-first over manifold edges, component by component.
  std::vector<signed char> flip(m, -1);
  std::vector<int> queue, members;
  for (int seed = 0; seed < m; ++seed) {
    if (flip[seed] >= 0 || degenerate(faces[seed])) continue;
    ++r.components;
    bool orientable = true, closed = true;
    queue.assign(1, seed);
    members.clear();
    flip[seed] = 0;
    for (size_t q = 0; q < queue.size(); ++q) {
      const int f = queue[q];
      members.push_back(f);
      for (int k = 0; k < 3; ++k) {
        const int a = faces[f][k], b = faces[f][(k + 1) % 3];
        const int g = neighbour_across(topology, f, a, b);
        if (g < 0 || degenerate(faces[g])) {
          closed = false;
          continue;
        }
        // As f will be: it runs a -> b unless flipped. g must then run the other way.
        const bool f_runs_ab = flip[f] == 0;
        const signed char want = runs(faces[g], a, b) == f_runs_ab ? 1 : 0;
        if (flip[g] < 0) {
          flip[g] = want;
          queue.push_back(g);
        } else if (flip[g] != want) {
          orientable = false;
        }
      }
    }
    if (!orientable) {
      ++r.nonorientable;
      for (int f : members) flip[f] = 0;
      continue;
    }
    int flips = 0;
    for (int f : members) flips += flip[f];
    if (flips == 0) continue;  // consistent already: left as it is, however it faces
    bool reverse_all = false;
    if (closed) {
      double volume = 0.0;  // six times the signed volume, as the faces will be
      for (int f : members) {
        const Face& t = faces[f];
        const Vec3 &p = mesh.positions[t[0]], &q = mesh.positions[t[1]], &s = mesh.positions[t[2]];
        const double v = p.dot(q.cross(s));
        volume += flip[f] ? -v : v;
      }
      reverse_all = volume < 0.0;
    } else {
      reverse_all = 2 * flips > static_cast<int>(members.size());
    }
    if (reverse_all)
      for (int f : members) flip[f] = static_cast<signed char>(1 - flip[f]);
  }
  for (int f = 0; f < m; ++f)
    if (flip[f] == 1) {
      std::swap(faces[f][1], faces[f][2]);
      ++r.flipped_faces;
    }
  return r;
}

}  // namespace curv::detail
