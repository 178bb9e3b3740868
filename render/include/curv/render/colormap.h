#pragma once
//! \file
//! Colour maps for per-vertex scalars (curvature maps, error maps) and the colour-bar legend
//! drawn beside each map in the built-in 5x7 font.
//!
//! The diverging map is the one the curvature PLY uses (curv::diverging_color in io/colormap.h):
//! blue (negative, concave) - white (0) - red (positive, convex), linear in each half, clamped
//! symmetrically at +-limit. A map and its bar drawn with the same limit agree pixel for pixel:
//! the bar's row for value v has exactly the colour a vertex of value v gets (before shading).
#include "curv/export.h"
#include "curv/render/image.h"

#include <string>
#include <vector>

namespace curv::render {

//! Colour of vertices without a value (no estimate, no ground truth): mid grey.
inline constexpr Rgb kMissingColor{0.5, 0.5, 0.5};

//! The diverging colour of `value` for the symmetric clamp `limit` (> 0), quantised to 8 bits as
//! curv::diverging_color does. \throw UsageError when limit is not positive and finite.
CURV_API Rgb diverging(double value, double limit);

//! diverging() of each value; NaN values get `missing`.
CURV_API std::vector<Rgb> diverging_colors(const std::vector<double>& values, double limit,
                                           Rgb missing = kMissingColor);

//! The colour-bar legend: a vertical gradient from +limit (top) to -limit (bottom) with a black
//! frame, five ticks (+-limit, +-limit/2, 0) labelled with tick_label(), a title above and, when
//! `show_missing`, a grey swatch labelled "N/A" below (its room is kept without it, so bars of one
//! size have the same gradient rectangle whether or not they show the swatch).
struct ColorBar {
  double limit = 1.0;  //!< > 0
  std::string title;   //!< drawn in capitals above the bar ("H", "K1", ...)
  bool show_missing = false;
  int text_scale = 1;  //!< integer scale of the 5x7 font
  int bar_width = 14;  //!< pixels
};

//! Text of a tick value: printf "%.3g" (e.g. "0.5", "-1.25", "3.2e-05" drawn as capitals).
CURV_API std::string tick_label(double v);

//! Width in pixels the legend needs (bar, ticks, the widest label and margins).
CURV_API int color_bar_width(const ColorBar& bar);

//! Where draw_color_bar() put the gradient: its inner rectangle (inside the frame) in image
//! pixels; row y of it shows the value limit x (1 - 2 (y - top + 0.5) / height).
struct BarRect {
  int x = 0, y = 0, width = 0, height = 0;
};

//! Draws the legend into the rectangle [x, x + color_bar_width) x [y, y + height) of `image`
//! (height >= 8 text lines; clipped at the image's border) on a white background.
//! \throw UsageError for a limit that is not positive and finite or a height too small.
CURV_API BarRect draw_color_bar(Image& image, int x, int y, int height, const ColorBar& bar);

//! `map` with a white strip of color_bar_width() on its right holding the legend, vertically
//! centred over 80% of the height. `rect`, when given, receives the gradient's rectangle.
CURV_API Image with_color_bar(const Image& map, const ColorBar& bar, BarRect* rect = nullptr);

}  // namespace curv::render
