#pragma once
//! \file
//! Deterministic distinct colours for segment labels, for the coloured PLY and for the
//! renderer (a segmentation is drawn by giving it per-face colours).
#include "curv/export.h"

#include <array>
#include <vector>

namespace curv::segment {

using Rgb = std::array<unsigned char, 3>;

//! n colours, the same for the same n on every platform, and a prefix of each other (colour i
//! does not depend on n). The first 20 are a fixed table of well-separated hues and lightnesses;
//! later ones step the hue by the golden angle, cycling through three saturation/value levels.
//! No colour is near white, black or grey (those are left for background and edges).
CURV_API std::vector<Rgb> region_palette(int n);

//! The colour of label i (i >= 0) in region_palette.
CURV_API Rgb region_color(int label);

//! Per-face colours: region_color(labels[f]). \throw UsageError for a negative label.
CURV_API std::vector<Rgb> face_colors(const std::vector<int>& labels);

}  // namespace curv::segment
