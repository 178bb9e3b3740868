#include "curv/render/sheet.h"

#include "curv/core/error.h"

#include <algorithm>

namespace curv::render {

Sheet contact_sheet(const std::vector<Image>& panels, const std::vector<std::string>& labels,
                    const SheetOptions& o) {
  if (panels.empty()) throw UsageError("contact_sheet: no panels");
  if (labels.size() != panels.size())
    throw UsageError("contact_sheet: one label per panel is required");
  if (o.columns < 1 || o.gap < 0 || o.label_scale < 1)
    throw UsageError("contact_sheet: bad options");
  const int n = static_cast<int>(panels.size());
  const int cols = std::min(o.columns, n);
  const int rows = (n + cols - 1) / cols;
  const int strip = text_height(o.label_scale) + 4 * o.label_scale;
  std::vector<int> col_w(cols, 0), row_h(rows, 0);
  for (int i = 0; i < n; ++i) {
    col_w[i % cols] = std::max(col_w[i % cols], panels[i].width);
    row_h[i / cols] = std::max(row_h[i / cols], panels[i].height);
  }
  std::vector<int> col_x(cols), row_y(rows);
  int w = o.gap, h = o.gap;
  for (int c = 0; c < cols; ++c) {
    col_x[c] = w;
    w += col_w[c] + o.gap;
  }
  for (int r = 0; r < rows; ++r) {
    row_y[r] = h;
    h += strip + row_h[r] + o.gap;
  }
  Sheet sheet;
  sheet.image = Image(w, h);
  for (int i = 0; i < n; ++i) {
    const Image& im = panels[i];
    PanelRect rect{col_x[i % cols], row_y[i / cols] + strip, im.width, im.height};
    for (int y = 0; y < im.height; ++y)
      std::copy(im.pixel(0, y), im.pixel(0, y) + 4 * im.width,
                sheet.image.pixel(rect.x, rect.y + y));
    const int tw = text_width(labels[i], o.label_scale);
    draw_text(sheet.image, rect.x + (im.width - tw) / 2, row_y[i / cols] + 2 * o.label_scale,
              labels[i], o.label_scale, {0, 0, 0});
    sheet.panels.push_back(rect);
  }
  return sheet;
}

}  // namespace curv::render
