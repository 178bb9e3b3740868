#pragma once
//! \file
//! Drawing extracted lines with hidden-line removal on OSMesa.
//!
//! Pass 1 draws the mesh (optionally shaded) into the depth buffer with polygon offset (rtsc's
//! 5, 30), back faces culled. Pass 2 draws every line segment as a screen-space quad (a geometry
//! shader extrudes it by half the line width plus one pixel of feather, with round caps) whose
//! fragment shader computes the pixel's coverage analytically, so widths are exact and independent
//! of the driver's line-width support; depth test on, depth writes off. Each line type goes to its
//! own float channel (two RGBA16F targets) with MAX blending: the coverage of overlapping segments
//! does not add up, and the result does not depend on drawing order. With supersample N the
//! frame is drawn at N times the size and box-filtered down. The image is composited on the CPU:
//! background or shading, then the line types over it in the order boundaries, ridges, valleys,
//! apparent ridges, suggestive contours, contours (contours on top).
#include "curv/export.h"
#include "curv/render/camera.h"
#include "curv/render/context.h"
#include "curv/render/image.h"
#include "curv/render/lines.h"

#include <array>
#include <memory>
#include <string_view>
#include <vector>

namespace curv::render {

enum class Shading : std::uint8_t {
  none,     //!< the surface is drawn in the background colour: lines only
  lambert,  //!< diffuse, light at the eye
  toon,     //!< three bands of the same diffuse term
};
//! "none", "lambert", "toon". \throw UsageError on an unknown name.
CURV_API Shading parse_shading(std::string_view name);
CURV_API std::string_view name_of(Shading s);

//! A pixel counts toward a line type when its coverage exceeds this (it changes an 8-bit PNG).
inline constexpr double kPixelCoverageThreshold = 0.5 / 255.0;

struct DrawOptions {
  int supersample = 1;      //!< N >= 1: draw at N x the size, box-filter down
  double line_width = 2.5;  //!< pixels of the output image (rtsc draws its lines 2.5 wide)
  Shading shading = Shading::none;
  bool colored = false;  //!< each line type in its own colour (line_color), else `ink`
  Rgb ink{0.0, 0.0, 0.0};
  Rgb background{1.0, 1.0, 1.0};
  Rgb surface{1.0, 1.0, 1.0};  //!< base colour of the shaded surface
  double offset_factor = 5.0;  //!< glPolygonOffset of the mesh pass (rtsc's values)
  double offset_units = 30.0;
  bool cull_back_faces = true;
  //! Base colour of each triangle (segmentations); empty: `surface` everywhere. With shading
  //! `none` the colours are drawn unshaded.
  std::vector<Rgb> face_colors;
  //! Base colour of each vertex, interpolated across each triangle (curvature maps); empty:
  //! `face_colors` or `surface`. Not together with `face_colors`. With shading `none` the colours
  //! are drawn unshaded.
  std::vector<Rgb> vertex_colors;
  //! Shade with each triangle's own normal (flat facets) instead of the interpolated normals.
  bool flat_shading = false;
};

//! The colour of a line type in coloured mode (contours green, suggestive blue, as in rtsc).
CURV_API Rgb line_color(LineType t);

struct DrawResult {
  Image image;  //!< the composited picture, width x height
  //! Per line type: coverage x alpha in [0, 1] at each output pixel (top-down rows).
  std::array<std::vector<float>, kLineTypeCount> coverage;
  std::array<double, kLineTypeCount> ink{};        //!< sum of coverage
  std::array<long long, kLineTypeCount> pixels{};  //!< pixels above kPixelCoverageThreshold
  //! Window depth in [0, 1] of the mesh pass (after polygon offset; 1 where no surface), at the
  //! drawing resolution (width x supersample by height x supersample), top-down rows.
  std::vector<float> depth;
  int depth_width = 0, depth_height = 0;
  double draw_seconds = 0.0;     //!< GPU passes and readback
  double compose_seconds = 0.0;  //!< downsampling and compositing
};

//! Owns the OpenGL context, shaders and framebuffers; draw() may be called many times (the
//! comparison sheets reuse one Renderer). Not thread-safe; the context is current on the thread
//! that constructed it.
class CURV_API Renderer {
 public:
  //! \throw std::runtime_error if the OpenGL context or the shaders cannot be created.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  //! Draws `lines` over `mesh` seen by `camera` (its width x height is the output size).
  //! `normals` are used for shading only. Positions are sent to the GPU as floats relative to the
  //! camera's target, so large coordinates keep their precision.
  //! \throw UsageError for a size the driver cannot draw (width or height x supersample above
  //! max_framebuffer_size, or more than 45 million drawn pixels), a supersample below 1, a
  //! non-positive line width, or a normals array of the wrong size, face or vertex colours of the
  //! wrong size, or both given; std::runtime_error on an OpenGL failure.
  DrawResult draw(const Surface& mesh, const std::vector<Vec3>& normals, const LineSet& lines,
                  const Camera& camera, const DrawOptions& options);

  const GLContext& context() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace curv::render
