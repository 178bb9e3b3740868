#include "curv/render/camera.h"

#include "curv/core/error.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace curv::render {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

//! The world axes of the orbit frame (a, b, u) of `up`: their indices.
struct Frame {
  int a, b, u;
};
Frame frame_of(UpAxis up) {
  switch (up) {
    case UpAxis::x: return {1, 2, 0};
    case UpAxis::y: return {2, 0, 1};
    case UpAxis::z: break;
  }
  return {0, 1, 2};
}
//! The world vector of (ca, cb, cu) in the frame: each component placed, not summed, so the z frame
//! gives exactly the numbers of the plain formula.
Vec3 in_frame(const Frame& f, double ca, double cb, double cu) {
  Vec3 v;
  v[f.a] = ca;
  v[f.b] = cb;
  v[f.u] = cu;
  return v;
}

void check_size(int width, int height) {
  if (width < 1 || height < 1) throw UsageError("image size must be at least 1x1");
}

// Near/far planes that bracket the sphere seen from `eye` along `dir`, with a margin.
void set_planes(Camera& cam, const BoundingSphere& s) {
  const double along = (s.center - cam.eye).dot(cam.forward());
  const double r = std::max(s.radius, 1e-300);
  cam.far_plane = std::max(along + 1.5 * r, 1e-6 * r);
  double n = along - 1.5 * r;
  // Keep the depth range usable when the eye is close to or inside the sphere.
  n = std::max(n, std::max(1e-3 * r, cam.far_plane * 1e-5));
  cam.near_plane = n;
  if (cam.far_plane <= cam.near_plane) cam.far_plane = 2.0 * cam.near_plane;
}
}  // namespace

BoundingSphere bounding_sphere(const std::vector<Vec3>& positions, const std::vector<Face>& faces) {
  BoundingSphere s;
  std::vector<unsigned char> used;
  if (!faces.empty()) {
    used.assign(positions.size(), 0);
    for (const Face& f : faces)
      for (int v : f)
        if (v >= 0 && v < static_cast<int>(positions.size())) used[v] = 1;
  }
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  bool any = false;
  for (size_t i = 0; i < positions.size(); ++i) {
    if (!used.empty() && !used[i]) continue;
    lo = lo.cwiseMin(positions[i]);
    hi = hi.cwiseMax(positions[i]);
    any = true;
  }
  if (!any) return s;
  s.center = 0.5 * (lo + hi);
  double r2 = 0.0;
  for (size_t i = 0; i < positions.size(); ++i) {
    if (!used.empty() && !used[i]) continue;
    r2 = std::max(r2, (positions[i] - s.center).squaredNorm());
  }
  s.radius = std::sqrt(r2);
  return s;
}

Vec3 Camera::forward() const { return (target - eye).normalized(); }

Eigen::Matrix4d Camera::view_matrix() const {
  const Vec3 f = forward();
  Vec3 s = f.cross(up);
  if (s.norm() < 1e-12) {  // up parallel to the view axis: pick any perpendicular
    s = f.unitOrthogonal();
  }
  s.normalize();
  const Vec3 u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

double Camera::focal_pixels() const { return 0.5 * height / std::tan(0.5 * fov_y_degrees * kDeg); }

Eigen::Matrix4d Camera::projection_matrix() const {
  const double t = std::tan(0.5 * fov_y_degrees * kDeg);
  const double aspect = static_cast<double>(width) / height;
  const double n = near_plane, f = far_plane;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 1.0 / (aspect * t);
  p(1, 1) = 1.0 / t;
  p(2, 2) = -(f + n) / (f - n);
  p(2, 3) = -2.0 * f * n / (f - n);
  p(3, 2) = -1.0;
  return p;
}

Vec3 Camera::project(const Vec3& world) const {
  const Eigen::Vector4d c = projection_matrix() * view_matrix() * world.homogeneous();
  const double iw = 1.0 / c.w();
  const double xn = c.x() * iw, yn = c.y() * iw, zn = c.z() * iw;
  return Vec3(0.5 * (xn + 1.0) * width, 0.5 * (1.0 - yn) * height, 0.5 * (zn + 1.0));
}

double framing_distance(const BoundingSphere& sphere, int width, int height, double fov_y_degrees,
                        double framing) {
  check_size(width, height);
  if (!(sphere.radius > 0.0) || !std::isfinite(sphere.radius))
    // The surface's extent comes from the input (every vertex at one point): bad input, exit 2.
    throw InputError("cannot frame a surface of zero extent (bounding sphere radius 0)");
  if (!(framing > 0.0) || !(fov_y_degrees > 0.0 && fov_y_degrees < 179.0))
    throw UsageError("framing and field of view must be positive (fov below 179 degrees)");
  // Silhouette of a sphere of radius R at distance d: radius f R / sqrt(d^2 - R^2) pixels.
  const double f = 0.5 * height / std::tan(0.5 * fov_y_degrees * kDeg);
  const double rho = framing * std::min(width, height) / f;  // wanted tan of the angular radius
  return sphere.radius * std::sqrt(1.0 + 1.0 / (rho * rho));
}

std::string_view name_of(UpAxis axis) {
  switch (axis) {
    case UpAxis::x: return "x";
    case UpAxis::y: return "y";
    case UpAxis::z: break;
  }
  return "z";
}

UpAxis parse_up_axis(std::string_view name) {
  if (name == "x") return UpAxis::x;
  if (name == "y") return UpAxis::y;
  if (name == "z") return UpAxis::z;
  throw UsageError("up axis '" + std::string(name) + "': expected x, y or z");
}

OrbitAngles default_view(UpAxis up) {
  if (up == UpAxis::z) return {kDefaultAzimuth, kDefaultElevation};
  return {0.0, 0.0};
}

Camera orbit_camera(const BoundingSphere& sphere, double azimuth_degrees, double elevation_degrees,
                    double distance, int width, int height, double fov_y_degrees, UpAxis up) {
  check_size(width, height);
  if (!std::isfinite(azimuth_degrees) || !std::isfinite(elevation_degrees) ||
      !std::isfinite(distance))
    throw UsageError("view angles and distance must be finite");
  if (distance <= 0.0) distance = framing_distance(sphere, width, height, fov_y_degrees);
  if (!(sphere.radius > 0.0)) throw InputError("cannot frame a surface of zero extent");
  const double az = azimuth_degrees * kDeg, el = elevation_degrees * kDeg;
  const Frame fr = frame_of(up);
  const Vec3 dir =
      in_frame(fr, std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  Camera cam;
  cam.fov_y_degrees = fov_y_degrees;
  cam.width = width;
  cam.height = height;
  cam.target = sphere.center;
  cam.eye = sphere.center + distance * dir;
  // d(dir)/d(el): defined at every elevation.
  cam.up = in_frame(fr, -std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el));
  set_planes(cam, sphere);
  return cam;
}

Camera lookat_camera(const Vec3& eye, const Vec3& center, const BoundingSphere& sphere, int width,
                     int height, double fov_y_degrees, UpAxis up) {
  check_size(width, height);
  if (!eye.allFinite() || !center.allFinite()) throw UsageError("look-at points must be finite");
  if ((eye - center).norm() <= 1e-12 * std::max(1.0, sphere.radius))
    throw UsageError("look-at: the eye and the centre must differ");
  Camera cam;
  cam.fov_y_degrees = fov_y_degrees;
  cam.width = width;
  cam.height = height;
  cam.eye = eye;
  cam.target = center;
  const Vec3 f = cam.forward();
  const Frame fr = frame_of(up);
  cam.up = std::abs(f[fr.u]) > 0.999 ? in_frame(fr, 0, 1, 0) : in_frame(fr, 0, 0, 1);
  BoundingSphere s = sphere;
  if (!(s.radius > 0.0)) s.radius = (eye - center).norm();
  set_planes(cam, s);
  return cam;
}

std::vector<OrbitAngles> sweep_angles(const ViewSweep& sweep, UpAxis up) {
  if (sweep.count < 1) throw UsageError("a view sweep needs at least one view");
  if (!(sweep.elevation >= -90.0 && sweep.elevation <= 90.0))
    throw UsageError("a ring's elevation must be in [-90, 90] degrees");
  const double a0 = default_view(up).azimuth;
  const int n = sweep.count;
  std::vector<OrbitAngles> out(static_cast<size_t>(n));
  const double golden = 180.0 * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    OrbitAngles& v = out[static_cast<size_t>(i)];
    if (sweep.kind == ViewSweep::Kind::ring) {
      v.azimuth = a0 + 360.0 * i / n;
      v.elevation = sweep.elevation;
    } else {
      const double s = 1.0 - (2.0 * i + 1.0) / n;
      v.azimuth = a0 + std::fmod(golden * i, 360.0);
      v.elevation = std::asin(std::clamp(s, -1.0, 1.0)) / kDeg;
    }
  }
  return out;
}

std::vector<Camera> sweep_cameras(const BoundingSphere& sphere, const ViewSweep& sweep,
                                  double distance, int width, int height, double fov_y_degrees,
                                  UpAxis up) {
  std::vector<Camera> cams;
  for (const OrbitAngles& v : sweep_angles(sweep, up))
    cams.push_back(
        orbit_camera(sphere, v.azimuth, v.elevation, distance, width, height, fov_y_degrees, up));
  return cams;
}

}  // namespace curv::render
