// The slivers tessellation's insertion step (ground_truth.h): near-duplicate vertices, slivers and
// valence-3 vertices inserted into an irregular mesh, every new vertex on the analytic surface.
#include "curv/surfaces/tessellate.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace curv::detail {

namespace {

constexpr double kMinRatio = 0.01, kMaxRatio = 0.05;  //!< near-duplicate distance / median edge
constexpr double kFaceSplitShare = 0.5;   //!< face splits (valence 3) among the insertions
constexpr double kFatEdge = 0.2;          //!< no split of a face with a shorter edge (x median)
constexpr double kMinNormalCosine = 0.5;  //!< new triangles within 60 degrees of the exact normal
constexpr double kMaxStep = 0.5;          //!< the new vertex within half the way to its target
constexpr double kMinArea = 1e-6;         //!< least twice-area of a new triangle / base median^2
constexpr int kDistanceIterations = 4;    //!< fixed-point steps of the distance to the source
constexpr int kMedianPasses = 3;          //!< fixed-point passes of the final median edge length

//! One inserted vertex: the source it nearly duplicates, the parameter-space direction from the
//! source it lies in, and its distance to the source as a multiple of the median edge length.
struct Insertion {
  int source;
  Param offset;
  double ratio;
};

//! A split: the faces it replaces and the faces it makes; kNew stands for the new vertex.
constexpr int kNew = -1;
struct Split {
  Param offset = Param::Zero();             //!< from the source towards the new vertex
  std::vector<std::pair<int, Face>> faces;  //!< (replaced face, new face), replaced faces first
};

//! A new vertex's parameter and its step along the offset (1: the whole offset).
struct Placed {
  Param param;
  double step;
};

//! Fisher-Yates with the project's generator.
template <class T>
void shuffle(std::vector<T>& items, Rng& rng) {
  for (std::size_t i = items.size(); i > 1; --i) {
    const auto drawn = static_cast<std::size_t>(rng.uniform() * static_cast<double>(i));
    const std::size_t j = std::min(i - 1, drawn);
    std::swap(items[i - 1], items[j]);
  }
}

//! f rotated so that it starts with vertex v (v must be a corner of f).
Face starting_at(const Face& f, int v) {
  if (f[1] == v) return {f[1], f[2], f[0]};
  if (f[2] == v) return {f[2], f[0], f[1]};
  return f;
}

double median_edge(const std::vector<Vec3>& positions, const std::vector<Face>& faces) {
  Surface s;
  s.positions = positions;
  s.faces = faces;
  return median_edge_length(s);
}

//! The mesh being split, with the positions, exact normals and incident faces of its vertices.
class Inserter {
 public:
  Inserter(const AnalyticModel& model, ParamMesh& mesh) : model_(model), mesh_(mesh) {
    for (const Param& q : mesh.params) {
      const SurfacePoint sp = model.evaluate(q);
      position_.push_back(sp.position);
      normal_.push_back(sp.normal);
    }
    incident_.resize(mesh.params.size());
    for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f)
      for (int v : mesh.faces[f]) incident_[v].push_back(f);
    base_median_ = median_edge(position_, mesh.faces);
  }

  bool referenced(int v) const { return !incident_[v].empty(); }

  //! Splits a face or an edge at `source` (the kind drawn, the other one if it has no valid
  //! split); false when neither has.
  bool insert_at(int source, Rng& rng) {
    const double ratio = kMinRatio * std::pow(kMaxRatio / kMinRatio, rng.uniform());
    const bool face_first = rng.uniform() < kFaceSplitShare;
    for (const bool face : {face_first, !face_first}) {
      std::vector<Split> splits = face ? face_splits(source, rng) : edge_splits(source);
      shuffle(splits, rng);
      for (const Split& s : splits) {
        const Placed placed = place(source, s.offset, ratio * base_median_);
        if (!valid(s, placed)) continue;
        apply(s, placed.param);
        inserted_.push_back({source, s.offset, ratio});
        return true;
      }
    }
    return false;
  }

  //! Moves every inserted vertex to its ratio x the median edge length of the final mesh (a
  //! fixed point: the median hardly depends on the short edges' exact lengths).
  void place_at_final_median() {
    const int first = static_cast<int>(mesh_.params.size() - inserted_.size());
    for (int pass = 0; pass < kMedianPasses; ++pass) {
      const double h = median_edge(position_, mesh_.faces);
      for (std::size_t i = 0; i < inserted_.size(); ++i) {
        const Insertion& in = inserted_[i];
        const int v = first + static_cast<int>(i);
        mesh_.params[v] = place(in.source, in.offset, in.ratio * h).param;
        position_[v] = model_.position(mesh_.params[v]);
      }
    }
  }

 private:
  //! Every edge of the face at least kFatEdge base medians long.
  bool fat(int f) const {
    const Face& t = mesh_.faces[f];
    for (int i = 0; i < 3; ++i)
      if ((position_[t[i]] - position_[t[(i + 1) % 3]]).norm() < kFatEdge * base_median_)
        return false;
    return true;
  }

  //! Face splits at `a`: towards a random point of the middle half of the opposite edge.
  std::vector<Split> face_splits(int a, Rng& rng) const {
    std::vector<Split> out;
    for (int f : incident_[a]) {
      if (!fat(f)) continue;
      const Face t = starting_at(mesh_.faces[f], a);
      const int b = t[1], c = t[2];
      const double w = rng.uniform(0.25, 0.75);
      Split s;
      const Param& qa = mesh_.params[a];
      s.offset = (1.0 - w) * model_.chart_offset(qa, mesh_.params[b]) +
                 w * model_.chart_offset(qa, mesh_.params[c]);
      s.faces = {{f, Face{a, b, kNew}}, {f, Face{b, c, kNew}}, {f, Face{c, a, kNew}}};
      out.push_back(std::move(s));
    }
    return out;
  }

  //! Edge splits at `a`: interior edges (a, b) between two fat faces.
  std::vector<Split> edge_splits(int a) const {
    std::vector<Split> out;
    for (int f : incident_[a]) {
      const Face t = starting_at(mesh_.faces[f], a);  // (a, b, c)
      const int b = t[1], c = t[2];
      int twin = -1, d = -1;  // the face (b, a, d)
      for (int g : incident_[a]) {
        const Face u = starting_at(mesh_.faces[g], b);
        if (g != f && u[0] == b && u[1] == a) {
          twin = g;
          d = u[2];
        }
      }
      if (twin < 0 || !fat(f) || !fat(twin)) continue;
      Split s;
      s.offset = model_.chart_offset(mesh_.params[a], mesh_.params[b]);
      s.faces = {{f, Face{a, kNew, c}},
                 {twin, Face{b, kNew, d}},
                 {f, Face{kNew, b, c}},
                 {twin, Face{kNew, a, d}}};
      out.push_back(std::move(s));
    }
    return out;
  }

  //! The surface point at `distance` from the source along `offset` (a few fixed-point steps of
  //! the parameter step: the distance is nearly linear in it).
  Placed place(int source, const Param& offset, double distance) const {
    const Param& q0 = mesh_.params[source];
    const Vec3& x0 = position_[source];
    double t = 1.0;
    for (int i = 0; i < kDistanceIterations; ++i) {
      const double now = (model_.position(model_.on_surface(q0 + t * offset)) - x0).norm();
      if (!(now > 0.0)) break;
      t *= distance / now;
    }
    return {model_.on_surface(q0 + t * offset), t};
  }

  //! The new vertex stays near its source, every new triangle has some area and a normal within
  //! 60 degrees of the exact normal at each of its corners (no fold).
  bool valid(const Split& s, const Placed& placed) const {
    if (!(placed.step <= kMaxStep)) return false;
    const SurfacePoint sp = model_.evaluate(placed.param);
    for (const auto& [replaced, t] : s.faces) {
      Vec3 x[3], n[3];
      for (int i = 0; i < 3; ++i) {
        x[i] = t[i] == kNew ? sp.position : position_[t[i]];
        n[i] = t[i] == kNew ? sp.normal : normal_[t[i]];
      }
      const Vec3 cross = (x[1] - x[0]).cross(x[2] - x[0]);
      const double area = cross.norm();
      if (!(area > kMinArea * base_median_ * base_median_)) return false;
      for (const Vec3& ni : n)
        if (cross.dot(ni) < kMinNormalCosine * area) return false;
    }
    return true;
  }

  void apply(const Split& s, const Param& q) {
    const int p = static_cast<int>(mesh_.params.size());
    const SurfacePoint sp = model_.evaluate(q);
    mesh_.params.push_back(q);
    position_.push_back(sp.position);
    normal_.push_back(sp.normal);
    incident_.emplace_back();
    std::vector<int> rewritten;
    for (const auto& [parent, t] : s.faces) {
      Face face = t;
      for (int& v : face) v = v == kNew ? p : v;
      int slot = parent;
      if (std::find(rewritten.begin(), rewritten.end(), parent) == rewritten.end()) {
        for (int v : mesh_.faces[parent]) std::erase(incident_[v], parent);
        mesh_.faces[parent] = face;
        rewritten.push_back(parent);
      } else {
        slot = static_cast<int>(mesh_.faces.size());
        mesh_.faces.push_back(face);
        if (!mesh_.face_region.empty()) mesh_.face_region.push_back(mesh_.face_region[parent]);
      }
      for (int v : face) incident_[v].push_back(slot);
    }
  }

  const AnalyticModel& model_;
  ParamMesh& mesh_;
  std::vector<Vec3> position_, normal_;
  std::vector<std::vector<int>> incident_;  //!< faces per vertex
  std::vector<Insertion> inserted_;         //!< in insertion order (the vertices after the base)
  double base_median_ = 0.0;                //!< median edge length of the irregular mesh
};

}  // namespace

int insert_slivers(const AnalyticModel& model, ParamMesh& mesh, int count, Rng& rng) {
  if (count <= 0 || mesh.faces.empty()) return 0;
  Inserter inserter(model, mesh);
  std::vector<int> order;
  for (int v = 0; v < static_cast<int>(mesh.params.size()); ++v)
    if (inserter.referenced(v)) order.push_back(v);
  shuffle(order, rng);
  int inserted = 0;
  for (std::size_t i = 0; i < order.size() && inserted < count; ++i)
    if (inserter.insert_at(order[i], rng)) ++inserted;
  inserter.place_at_final_median();
  return inserted;
}

}  // namespace curv::detail
