#pragma once
//! \file
//! Re-expressing curvature tensors in another tangent frame (Rusinkiewicz 2004, section 3):
//! the old frame is first rotated by the smallest rotation taking its normal onto the new normal,
//! then the tensor's components are transformed by the in-plane rotation between the frames.
#include "curv/core/surface.h"
#include "curv/export.h"

#include <array>

namespace curv {

//! Symmetric 2x2 tensor [[e, f], [f, g]] in a frame (u, v).
struct Tensor2 {
  double e = 0, f = 0, g = 0;
};
//! Symmetric 2x2x2 tensor (C111, C112, C122, C222) in a frame (u, v).
using Tensor3 = std::array<double, 4>;

//! Rotates (u, v) about the axis cross(u x v, new_normal) so that u x v becomes new_normal.
//! When the normals are opposite the frame is flipped about u.
CURV_API void rotate_frame(Vec3& u, Vec3& v, const Vec3& new_normal);

//! The tensor given in frame (old_u, old_v), expressed in frame (new_u, new_v) of a possibly
//! different normal.
CURV_API Tensor2 project_tensor(const Tensor2& t, const Vec3& old_u, const Vec3& old_v,
                                const Vec3& new_u, const Vec3& new_v);
CURV_API Tensor3 project_tensor(const Tensor3& c, const Vec3& old_u, const Vec3& old_v,
                                const Vec3& new_u, const Vec3& new_v);

//! A frame (u, v) with what every projection from or to it computes of it: the normal u x v and
//! that normal normalised. For a frame used in many projections (a vertex's, against each of its
//! faces'): the results are those of the functions above, bit for bit.
struct PreparedFrame {
  Vec3 u, v, normal, unit_normal;
};
CURV_API PreparedFrame prepare_frame(const Vec3& u, const Vec3& v);
CURV_API Tensor2 project_tensor(const Tensor2& t, const PreparedFrame& from,
                                const PreparedFrame& to);
CURV_API Tensor3 project_tensor(const Tensor3& c, const PreparedFrame& from,
                                const PreparedFrame& to);

//! The tensor (given in an orthonormal frame (u, v)) re-expressed in the rotated frame whose first
//! axis has coordinates (cu, cv) in (u, v) and whose second axis is (-cv, cu).
CURV_API Tensor3 rotate_tensor(const Tensor3& c, double cu, double cv);

}  // namespace curv
