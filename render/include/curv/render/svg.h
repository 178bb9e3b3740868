#pragma once
//! \file
//! Vector output: the visible parts of the extracted lines, chained into polylines, as SVG.
#include "curv/export.h"
#include "curv/render/camera.h"
#include "curv/render/draw.h"
#include "curv/render/lines.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace curv::render {

//! A visible polyline in output-image pixels (top-left origin, y down).
struct Polyline {
  LineType type = LineType::contour;
  std::vector<Eigen::Vector2d> points;
  double alpha = 1.0;  //!< mean alpha of the piece (pieces are split where it changes by 1/8)
};

//! Chains the segments of each type through their shared endpoint keys (Segment::key), samples
//! each chain every half output pixel and keeps the runs that pass the same depth test as the
//! drawing (the line point's window depth <= the mesh depth at its pixel, from
//! DrawResult::depth, plus a tolerance of 1e-6 for the float/double difference). Off-screen
//! parts are dropped. Deterministic.
CURV_API std::vector<Polyline> visible_polylines(const LineSet& lines, const Camera& camera,
                                                 const DrawResult& drawn);

//! Writes the polylines as an SVG of the camera's size (white background, one group per line
//! type, round caps and joins, the drawing's line width and colours), atomically.
//! \throw OutputError when the file cannot be written.
CURV_API void write_svg(const std::string& path, const std::vector<Polyline>& polylines, int width,
                        int height, const DrawOptions& options);

}  // namespace curv::render
