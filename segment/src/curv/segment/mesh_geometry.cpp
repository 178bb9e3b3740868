#include "curv/segment/mesh_geometry.h"

#include "curv/normals/normals.h"

namespace curv::detail {

MeshGeometry::MeshGeometry(const Surface& mesh_, const MeshTopology& topo_,
                           const std::vector<unsigned char>& sharp_)
    : mesh(mesh_), topo(topo_), sharp(sharp_), normal(face_normals(mesh_)) {
  const int nf = mesh.num_faces(), ne = topo.num_edges();
  face_area.resize(nf);
  centroid.resize(nf);
  for (int f = 0; f < nf; ++f) {
    const Face& fv = mesh.faces[f];
    const Vec3& p0 = mesh.positions[fv[0]];
    const Vec3& p1 = mesh.positions[fv[1]];
    const Vec3& p2 = mesh.positions[fv[2]];
    face_area[f] = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    centroid[f] = (p0 + p1 + p2) / 3.0;
  }
  edge_length.resize(ne);
  convex.assign(ne, 0);
  for (int e = 0; e < ne; ++e) {
    const Edge& ed = topo.edges()[e];
    edge_length[e] = (mesh.positions[ed.v0] - mesh.positions[ed.v1]).norm();
    if (ed.face_count != 2) continue;
    // Convex: the vertex of f1 off the edge lies below f0's plane (the unnormalized normal: only
    // the sign of the product is read).
    const Face& f0 = mesh.faces[ed.f0];
    const Face& f1 = mesh.faces[ed.f1];
    int opp = f1[0];
    for (int k = 0; k < 3; ++k)
      if (f1[k] != ed.v0 && f1[k] != ed.v1) opp = f1[k];
    const Vec3& q0 = mesh.positions[f0[0]];
    const Vec3 n0 = (mesh.positions[f0[1]] - q0).cross(mesh.positions[f0[2]] - q0);
    convex[e] = n0.dot(mesh.positions[opp] - mesh.positions[ed.v0]) < 0.0;
  }
}

}  // namespace curv::detail
