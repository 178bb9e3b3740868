#pragma once
//! \file
//! A perspective pinhole camera, its default framing of a mesh's bounding sphere, and the
//! projection used both by the GPU (as float matrices) and by CPU-side code (visibility for SVG,
//! tests) in double precision.
//!
//! Conventions: world units are the mesh's; image pixel (0, 0) is the top-left corner of the
//! top-left pixel, x to the right, y down; a pixel's centre is at (i + 0.5, j + 0.5). The orbit is
//! defined about the world z axis (the analytic test surfaces are z-up: the torus's axis, the
//! bump's height); the screen's up vector is the derivative of the eye position with respect to the
//! elevation, so it is defined at every elevation, including straight above.
#include "curv/core/surface.h"
#include "curv/export.h"

#include <Eigen/Core>

#include <vector>

namespace curv::render {

struct BoundingSphere {
  Vec3 center = Vec3::Zero();
  double radius = 0.0;
};

//! Centre of the axis-aligned bounding box and the largest distance from it to a point: simple,
//! deterministic, and within sqrt(3) of the minimal sphere. Empty input gives radius 0.
//! Only vertices used by a face count when `faces` is not empty.
CURV_API BoundingSphere bounding_sphere(const std::vector<Vec3>& positions,
                                        const std::vector<Face>& faces = {});

struct CURV_API Camera {
  Vec3 eye = Vec3(0, 0, 5);
  Vec3 target = Vec3::Zero();
  Vec3 up = Vec3(0, 1, 0);  //!< need not be orthogonal to the view axis; not parallel to it
  double fov_y_degrees = 40.0;
  int width = 820, height = 668;
  double near_plane = 0.1, far_plane = 100.0;

  //! World -> eye space (OpenGL convention: the camera looks along -z).
  Eigen::Matrix4d view_matrix() const;
  //! Eye -> clip space (OpenGL perspective, depth mapped to [-1, 1]).
  Eigen::Matrix4d projection_matrix() const;
  //! Focal length in pixels: (height / 2) / tan(fov_y / 2).
  double focal_pixels() const;
  //! Image position (x, y in pixels, top-left origin) and window depth in [0, 1] of a world point.
  //! Points behind the camera give a depth outside [0, 1].
  Vec3 project(const Vec3& world) const;
  //! Unit viewing direction (from the eye toward the target).
  Vec3 forward() const;
};

//! Default vertical field of view (degrees).
inline constexpr double kDefaultFovY = 40.0;
//! Default framing: the bounding sphere's silhouette circle has a radius of this fraction of the
//! smaller image side.
inline constexpr double kDefaultFraming = 0.45;
//! Default view: eye on the +z axis looking down -z with +y up on screen (az = -90, el = 90),
//! the reference renderer's initial view.
inline constexpr double kDefaultAzimuth = -90.0;
inline constexpr double kDefaultElevation = 90.0;

//! Distance from the sphere's centre at which its silhouette circle has radius
//! `framing x min(width, height)` pixels with the given field of view.
//! \throw InputError on a sphere of radius 0 (a surface of zero extent); UsageError on a
//! degenerate size or framing.
CURV_API double framing_distance(const BoundingSphere& sphere, int width, int height,
                                 double fov_y_degrees, double framing = kDefaultFraming);

//! Orbit camera about `sphere.center`: eye = center + distance x (cos el cos az, cos el sin az,
//! sin el) (degrees); `distance` <= 0 picks framing_distance(). Near and far planes bracket the
//! sphere. \throw InputError on a sphere of radius 0; UsageError on a degenerate size, or an eye
//! inside the sphere's centre.
CURV_API Camera orbit_camera(const BoundingSphere& sphere, double azimuth_degrees,
                             double elevation_degrees, double distance, int width, int height,
                             double fov_y_degrees = kDefaultFovY);

//! Look-at camera: eye at `eye`, looking at `center`, screen up as close to +z as possible (+y
//! when looking along z). Near and far planes bracket `sphere`.
//! \throw UsageError when eye == center or the size is degenerate.
CURV_API Camera lookat_camera(const Vec3& eye, const Vec3& center, const BoundingSphere& sphere,
                              int width, int height, double fov_y_degrees = kDefaultFovY);

}  // namespace curv::render
