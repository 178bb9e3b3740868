#pragma once
//! \file Analytic test surfaces with exact curvature, normals, principal directions and the
//! curvature derivative tensor, their tessellations and the project's noise model
//! (../shared/reference/algorithms.md section 0).
#include "curv/core/curvature.h"
#include "curv/core/surface.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace curv {

enum class AnalyticSurface : std::uint8_t {
  sphere,         //!< radius 1
  ellipsoid,      //!< semi-axes (1.5, 1.0, 0.75)
  torus,          //!< R = 4, r = 1; outer equator (k1, k2) = (1.0, 0.2)
  cylinder,       //!< radius 1, height 4, open
  helicoid,       //!< (u cos v, u sin v, c v), u in [-1, 1], v in [-pi, pi], c = 0.5 ... see .cpp
  monkey_saddle,  //!< z = x^3 - 3 x y^2 on the unit disc
  cylinder_cone,  //!< cylinder of radius 1 joined to a cone: a crease circle (paper Fig. 7)
  gaussian_bump,  //!< z = exp(-rho^2 / (2 s^2)), s = 0.25, on the square [-1, 1]^2
};

enum class Tessellation : std::uint8_t {
  regular,    //!< parameter grid, split into triangles
  irregular,  //!< random parameter points, Delaunay in the parameter domain (periodic where the
              //!< surface is), by qhull
  mixed,      //!< polar grid with bad-aspect and polar-distorted triangles (the saddle of Fig. 4b)
};

//! Parse/print names: "sphere", "ellipsoid", "torus", "cylinder", "helicoid", "monkey-saddle",
//! "cylinder-cone", "gaussian-bump"; "regular", "irregular", "mixed".
//! \throw UsageError on an unknown name.
AnalyticSurface parse_analytic_surface(std::string_view name);
Tessellation parse_tessellation(std::string_view name);
std::string_view name_of(AnalyticSurface s);
std::string_view name_of(Tessellation t);

//! Exact differential geometry at one surface point, in the conventions of curvature.h
//! (outward normal, k1 >= k2, (d1, d2, n) right-handed, derivative tensor in the (d1, d2) frame).
struct TruthVertex {
  double k1 = 0, k2 = 0;
  Vec3 normal = Vec3::Zero(), d1 = Vec3::Zero(), d2 = Vec3::Zero();
  std::array<double, 4> dcurv{0, 0, 0, 0};  //!< (a, b, c, d); valid when has_dcurv
  bool has_dcurv = false;                   //!< false on creases and umbilics (sphere)
  bool interior = true;  //!< away from open boundaries (and from the crease of cylinder-cone)
};

struct GenerateOptions {
  AnalyticSurface surface = AnalyticSurface::torus;
  Tessellation tessellation = Tessellation::regular;
  int vertices = 10000;  //!< target vertex count (the result is within a few percent)
  double noise = 0.0;    //!< displacement = noise x median edge length, uniform random direction
  std::uint64_t seed = 1;
};

struct GeneratedSurface {
  Surface mesh;                    //!< outward-oriented triangle mesh (positions after noise)
  std::vector<TruthVertex> truth;  //!< exact values at each vertex's point before noise
};

//! Tessellates an analytic surface. Deterministic for the same options (any platform with IEEE
//! doubles: the random generator and its distributions are the project's own).
//! \throw UsageError for combinations that do not exist (e.g. vertices < 16).
GeneratedSurface generate_surface(const GenerateOptions& options);

//! Moves every vertex by `noise x median edge length` along a uniform random unit direction
//! (the project's noise model). Deterministic for the seed.
void add_noise(Surface& mesh, double noise, std::uint64_t seed);

}  // namespace curv
