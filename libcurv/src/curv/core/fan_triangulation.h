#pragma once
// Private to libcurv: the fan triangulation of a polygon, the one the readers (io/parse.h) and
// make_mesh (core/make_surface.h) apply.
#include "curv/core/surface.h"

#include <cstddef>

namespace curv::detail {

//! Appends the fan triangulation (c0, ci, ci+1) of polygon `corners[0..n)` to `s`, recording
//! `polygon` in face_source. Precondition: n >= 3.
inline void add_polygon(Surface& s, const int* corners, std::size_t n, int polygon) {
  for (std::size_t i = 1; i + 1 < n; ++i) {
    s.faces.push_back({corners[0], corners[i], corners[i + 1]});
    s.face_source.push_back(polygon);
  }
}

}  // namespace curv::detail
