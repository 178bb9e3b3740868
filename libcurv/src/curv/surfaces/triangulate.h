#pragma once
//! \file
//! Triangulation helpers of the surface generator (private to curv/surfaces): Delaunay
//! triangulations of the plane, strip and flat torus by qhull, convex hulls, structured grids and
//! rings of vertices joined by "zipper" strips.
#include "curv/core/surface.h"

#include <vector>

namespace curv::detail {

using Vec2 = Eigen::Vector2d;

//! Periodicity of a 2D domain: a period of 0 means "not periodic" along that axis. Points of a
//! periodic axis must lie in [origin, origin + period).
struct PlaneDomain {
  double period_x = 0.0, origin_x = 0.0;
  double period_y = 0.0, origin_y = 0.0;
};

//! Delaunay triangulation (qhull "d Qt Qbb Qz") of the points, counter-clockwise. Periodic axes
//! are handled by replicating the points near the opposite side, triangulating, keeping each
//! periodic class of triangles once (the copy whose smallest shift along each axis is zero) and
//! mapping the copies back. Zero-area triangles (collinear points on a straight border) are
//! dropped. \throw std::runtime_error if qhull fails.
std::vector<Face> delaunay_2d(const std::vector<Vec2>& points, const PlaneDomain& domain);

//! Convex hull (qhull "Qt") of 3D points that surround the origin, faces oriented outward.
std::vector<Face> convex_hull_3d(const std::vector<Vec3>& points);

//! Grid of na x nb nodes, node (i, j) = i + na j, each cell split along its (i, j)-(i+1, j+1)
//! diagonal, counter-clockwise in (i, j). Periodic axes wrap around (no duplicate nodes).
std::vector<Face> grid_faces(int na, int nb, bool periodic_a, bool periodic_b);

//! A ring of vertices at angles `turns` (fractions of a full turn, increasing, in [0, 1)),
//! with consecutive vertex indices starting at `first`.
struct Ring {
  int first = 0;
  std::vector<double> turns;
};

//! Triangulates the annulus between ring `a` (below) and ring `b` (above): counter-clockwise in
//! the (angle, height) plane. Adds size(a) + size(b) triangles.
void zip_rings(const Ring& a, const Ring& b, std::vector<Face>& faces);
//! Fan from a pole vertex below ring `b`, or above ring `a` (counter-clockwise as zip_rings).
void pole_below(int pole, const Ring& b, std::vector<Face>& faces);
void pole_above(const Ring& a, int pole, std::vector<Face>& faces);

//! Evenly spaced turns (j + offset) / count.
std::vector<double> even_turns(int count, double offset);

}  // namespace curv::detail
