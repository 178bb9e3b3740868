#pragma once
// Private to libcurv: the face-index check every way into a caller-built mesh makes (the
// topology's constructor, the normals without a topology, validate_surface).
#include "curv/core/surface.h"

namespace curv::detail {

//! \throw InputError "face t: vertex index v out of range (n vertices)" for the first face index
//! outside [0, mesh.num_vertices()).
void check_face_indices(const Surface& mesh);

}  // namespace curv::detail
