#pragma once
//! \file
//! A perspective pinhole camera, its default framing of a mesh's bounding sphere, and the
//! projection used both by the GPU (as float matrices) and by CPU-side code (visibility for SVG,
//! tests) in double precision.
//!
//! Conventions: world units are the mesh's; image pixel (0, 0) is the top-left corner of the
//! top-left pixel, x to the right, y down; a pixel's centre is at (i + 0.5, j + 0.5). The orbit is
//! defined about an up axis, the world z axis by default (the analytic test surfaces are z-up: the
//! torus's axis, the bump's height), or x or y (the Stanford scans are y-up); the screen's up
//! vector is the derivative of the eye position with respect to the elevation, so it is defined at
//! every elevation, including straight above.
#include "curv/core/surface.h"
#include "curv/export.h"

#include <Eigen/Core>

#include <cstdint>
#include <string_view>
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

//! The world axis an orbit turns about and the screen's up of its views at elevation 0.
//! The orbit's frame (a, b, u) is a cyclic permutation of (x, y, z), so right-handed: z: (x, y, z),
//! y: (z, x, y), x: (y, z, x); azimuth 0 looks from +a, azimuth 90 from +b.
enum class UpAxis : std::uint8_t { x, y, z };

//! "x", "y" or "z".
CURV_API std::string_view name_of(UpAxis axis);
//! The axis named "x", "y" or "z". \throw UsageError for another name.
CURV_API UpAxis parse_up_axis(std::string_view name);

//! Default vertical field of view (degrees).
inline constexpr double kDefaultFovY = 40.0;
//! Default framing: the bounding sphere's silhouette circle has a radius of this fraction of the
//! smaller image side.
inline constexpr double kDefaultFraming = 0.45;
//! Default view: eye on the +z axis looking down -z with +y up on screen (az = -90, el = 90),
//! the reference renderer's initial view.
inline constexpr double kDefaultAzimuth = -90.0;
inline constexpr double kDefaultElevation = 90.0;

//! An orbit's azimuth and elevation (degrees).
struct OrbitAngles {
  double azimuth = 0.0, elevation = 0.0;
};

//! The default view about `up`: z (the default): (kDefaultAzimuth, kDefaultElevation), from +z
//! with +y up; y and x: (0, 0), from +a (+z for y, +y for x) with the up axis up, the front of an
//! upright scan.
CURV_API OrbitAngles default_view(UpAxis up);

//! Distance from the sphere's centre at which its silhouette circle has radius
//! `framing x min(width, height)` pixels with the given field of view.
//! \throw InputError on a sphere of radius 0 (a surface of zero extent); UsageError on a
//! degenerate size or framing.
CURV_API double framing_distance(const BoundingSphere& sphere, int width, int height,
                                 double fov_y_degrees, double framing = kDefaultFraming);

//! Orbit camera about `sphere.center`: eye = center + distance x (cos el cos az a + cos el sin az b
//! + sin el u) (degrees; (a, b, u) the frame of `up`), screen up d(eye)/d(el); `distance` <= 0
//! picks framing_distance(). Near and far planes bracket the sphere. \throw InputError on a sphere
//! of radius 0; UsageError on a degenerate size, or an eye inside the sphere's centre.
CURV_API Camera orbit_camera(const BoundingSphere& sphere, double azimuth_degrees,
                             double elevation_degrees, double distance, int width, int height,
                             double fov_y_degrees = kDefaultFovY, UpAxis up = UpAxis::z);

//! Look-at camera: eye at `eye`, looking at `center`, screen up as close to the `up` axis as
//! possible (the frame's b axis when looking along it: +y for z). Near and far planes bracket
//! `sphere`. \throw UsageError when eye == center or the size is degenerate.
CURV_API Camera lookat_camera(const Vec3& eye, const Vec3& center, const BoundingSphere& sphere,
                              int width, int height, double fov_y_degrees = kDefaultFovY,
                              UpAxis up = UpAxis::z);

//! Default elevation (degrees) of a ring of views.
inline constexpr double kDefaultRingElevation = 20.0;

//! A set of views of one object, all at one distance (the same framing of the bounding sphere).
struct ViewSweep {
  enum class Kind : std::uint8_t {
    sphere,  //!< evenly spread on the view sphere: a Fibonacci (golden-angle) spiral
    ring     //!< evenly spaced azimuths at one elevation
  };
  Kind kind = Kind::sphere;
  int count = 1;                             //!< views, >= 1
  double elevation = kDefaultRingElevation;  //!< ring: degrees, in [-90, 90]
};

//! The orbit angles of the sweep's views about its up axis, starting at the default view's
//! azimuth a0 (default_view(up)). sphere: view i at sin(el) = 1 - (2i + 1) / N, az = a0 + i x the
//! golden angle (180 (3 - sqrt 5) degrees), deterministic; ring: az = a0 + 360 i / N at the
//! ring's elevation. \throw UsageError for a count < 1 or an elevation outside [-90, 90].
CURV_API std::vector<OrbitAngles> sweep_angles(const ViewSweep& sweep, UpAxis up = UpAxis::z);

//! One orbit camera per view of the sweep (orbit_camera of each angle pair, at `distance`, <= 0:
//! framing_distance()), in the order of sweep_angles.
CURV_API std::vector<Camera> sweep_cameras(const BoundingSphere& sphere, const ViewSweep& sweep,
                                           double distance, int width, int height,
                                           double fov_y_degrees = kDefaultFovY,
                                           UpAxis up = UpAxis::z);

}  // namespace curv::render
