#pragma once
//! \file
//! Contact sheets: panels in a grid, each with its own label in a strip above it (the
//! built-in 5x7 font), on a white background; the layout is returned so callers (and tests) know
//! where each panel landed.
#include "curv/export.h"
#include "curv/render/image.h"

#include <string>
#include <vector>

namespace curv::render {

struct PanelRect {
  int x = 0, y = 0, width = 0, height = 0;  //!< the panel's image inside the sheet (label excluded)
};

struct Sheet {
  Image image;
  std::vector<PanelRect> panels;  //!< one per input panel, in input order
};

struct SheetOptions {
  int columns = 1;      //!< panels per row (>= 1); rows fill left to right, top to bottom
  int gap = 8;          //!< pixels between panels and around the sheet
  int label_scale = 2;  //!< integer scale of the label font
};

//! Lays `panels` out in rows of `options.columns`; every cell is as wide as the widest panel of
//! its column and as tall as the tallest of its row; panels are top-left aligned in their cells,
//! each label centred in the strip above its panel (labels longer than the panel are clipped by
//! the sheet's border only). \throw UsageError when there are no panels, a label is missing
//! (labels.size() != panels.size()) or an option is out of range.
CURV_API Sheet contact_sheet(const std::vector<Image>& panels,
                             const std::vector<std::string>& labels,
                             const SheetOptions& options = {});

}  // namespace curv::render
