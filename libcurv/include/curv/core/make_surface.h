#pragma once
//! \file
//! Surfaces from the caller's own arrays, checked as the readers check files: factories from
//! std::vector, from polygon lists (fan-triangulated as the readers do) and from Eigen matrices of
//! any arithmetic scalar type, and the check itself, validate_surface, which every estimator's
//! entry point applies to a surface the caller built by hand.
#include "curv/core/error.h"
#include "curv/core/surface.h"
#include "curv/export.h"

#include <Eigen/Core>

#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace curv {

//! Throws InputError (naming the first offending element) unless `surface` is well formed:
//! finite positions; for meshes, every face index in [0, num_vertices()); `normals` empty or one
//! finite normal per vertex; `face_source` empty or one entry per face, in [0, input_face_count)
//! when input_face_count > 0. A point cloud has no faces. Degenerate faces (a repeated corner)
//! are allowed: the estimators skip them, as they do in files.
CURV_API void validate_surface(const Surface& surface);

//! A triangle mesh of `positions` and `faces` (counter-clockwise seen from outside); face_source
//! is the identity. \throw InputError as validate_surface.
CURV_API Surface make_mesh(std::vector<Vec3> positions, std::vector<Face> faces);

//! A mesh of polygons of 3 or more corners each, fan-triangulated (c0, ci, ci+1) as the readers
//! do; face_source maps every triangle to its polygon and input_face_count is polygons.size().
//! \throw InputError for a polygon of fewer than 3 corners, or as validate_surface.
CURV_API Surface make_mesh(std::vector<Vec3> positions,
                           const std::vector<std::vector<int>>& polygons);

//! A point cloud, with one normal per point or none. \throw InputError as validate_surface.
CURV_API Surface make_point_cloud(std::vector<Vec3> positions, std::vector<Vec3> normals = {});

namespace detail {

//! The rows of an n x 3 matrix as points. \throw InputError when it has another column count.
template <class D>
std::vector<Vec3> rows_as_points(const Eigen::MatrixBase<D>& m, const char* what) {
  static_assert(std::is_arithmetic_v<typename D::Scalar>, "a matrix of numbers is needed");
  if (m.cols() != 3)
    throw InputError(std::string(what) + ": expected 3 columns, got " + std::to_string(m.cols()));
  std::vector<Vec3> out(static_cast<std::size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    out[static_cast<std::size_t>(i)] = Vec3(
        static_cast<double>(m(i, 0)), static_cast<double>(m(i, 1)), static_cast<double>(m(i, 2)));
  return out;
}

//! The rows of an m x 3 integer matrix as triangles. \throw InputError when it has another
//! column count or an index does not fit an int (validate_surface checks the vertex range).
template <class D>
std::vector<Face> rows_as_faces(const Eigen::MatrixBase<D>& f) {
  using T = typename D::Scalar;
  static_assert(std::is_integral_v<T>, "face indices must be of an integer type");
  if (f.cols() != 3) throw InputError("F: expected 3 columns, got " + std::to_string(f.cols()));
  std::vector<Face> out(static_cast<std::size_t>(f.rows()));
  for (Eigen::Index i = 0; i < f.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      const T x = f(i, k);
      bool fits = true;
      if constexpr (std::is_signed_v<T>) fits = x >= 0;
      if (fits)
        fits = static_cast<unsigned long long>(x) <=
               static_cast<unsigned long long>(std::numeric_limits<int>::max());
      if (!fits)
        throw InputError("face " + std::to_string(i) + ": vertex index " + std::to_string(x) +
                         " out of range");
      out[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] = static_cast<int>(x);
    }
  return out;
}

}  // namespace detail

//! A triangle mesh from Eigen matrices: V n x 3 of any arithmetic type (the positions, converted
//! to double), F m x 3 of any integer type (row t = triangle t). \throw InputError for other
//! shapes, or as validate_surface.
template <class DV, class DF>
Surface make_mesh(const Eigen::MatrixBase<DV>& V, const Eigen::MatrixBase<DF>& F) {
  return make_mesh(detail::rows_as_points(V, "V"), detail::rows_as_faces(F));
}

//! A point cloud from an n x 3 matrix of any arithmetic type. \throw InputError as above.
template <class DP>
Surface make_point_cloud(const Eigen::MatrixBase<DP>& P) {
  return make_point_cloud(detail::rows_as_points(P, "P"));
}

//! A point cloud with normals (N n x 3, one row per point). \throw InputError as above.
template <class DP, class DN>
Surface make_point_cloud(const Eigen::MatrixBase<DP>& P, const Eigen::MatrixBase<DN>& N) {
  return make_point_cloud(detail::rows_as_points(P, "P"), detail::rows_as_points(N, "N"));
}

}  // namespace curv
