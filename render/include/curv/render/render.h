#pragma once
//! \file
//! The whole line-drawing pipeline for one camera: per-vertex view fields, feature size,
//! line extraction, drawing and the statistics the `curv render` command reports.
#include "curv/core/curvature.h"
#include "curv/core/surface.h"
#include "curv/core/topology.h"
#include "curv/export.h"
#include "curv/render/camera.h"
#include "curv/render/draw.h"
#include "curv/render/lines.h"

#include <array>
#include <vector>

namespace curv::render {

struct RenderSettings {
  //! Line extraction; `lines.feature_size` <= 0 means automatic (feature_size() of the field
  //! being drawn). When comparing estimators, compute it once and set it here for all of them.
  LineOptions lines;
  DrawOptions draw;
};

struct LineTypeStats {
  int segments = 0;      //!< extracted segments (before hidden-line removal)
  double length = 0.0;   //!< their total length, world units
  double ink = 0.0;      //!< sum over output pixels of the drawn coverage x alpha
  long long pixels = 0;  //!< output pixels the type touches (coverage > kPixelCoverageThreshold)
};

struct RenderStats {
  double feature_size = 0.0;  //!< fs used (world units)
  bool feature_size_auto = true;
  double sc_threshold = 0.0;       //!< t (dimensionless)
  double sc_test_threshold = 0.0;  //!< T = t / fs^2
  double sc_fade = 0.0;            //!< F = 0.03 / fs^2 (0 without fading)
  double rv_threshold = 0.0;       //!< ridges/valleys: 0.1 / fs
  double ar_threshold = 0.0;       //!< apparent ridges: q1 > ar / fs (1 / world units)
  double ar_fade = 0.0;            //!< A / fs (0 without fading)
  std::array<LineTypeStats, kLineTypeCount> types;
  double fields_seconds = 0.0, lines_seconds = 0.0, draw_seconds = 0.0, compose_seconds = 0.0;
};

struct RenderOutput {
  DrawResult draw;
  LineSet lines;
  RenderStats stats;
};

//! Renders a line drawing of `mesh` with the curvature `field` (derivatives needed for
//! suggestive contours, ridges and valleys; apparent ridges need only k1, k2, d1, d2) and the
//! rendering `normals` (unit, one per vertex:
//! they give n.v and the shading). The camera's width x height is the image size.
//! `topology`: the mesh's when the caller has it (the one its estimate used), so it is not built
//! again; null (the default) builds it here.
//! \throw UsageError as extract_lines() and Renderer::draw() do, and for a topology of another
//! mesh.
CURV_API RenderOutput render_lines(Renderer& renderer, const Surface& mesh,
                                   const std::vector<Vec3>& normals, const CurvatureField& field,
                                   const Camera& camera, const RenderSettings& settings,
                                   const MeshTopology* topology = nullptr);

}  // namespace curv::render
