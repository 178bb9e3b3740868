#include "curv/render/colormap.h"

#include "curv/core/error.h"
#include "curv/io/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace curv::render {

namespace {

void check_limit(double limit) {
  if (!(limit > 0.0) || !std::isfinite(limit))
    throw UsageError("colour map: the clamp value must be positive and finite");
}

void fill_rect(Image& im, int x0, int y0, int w, int h, Rgb c) {
  const std::uint8_t px[4] = {to_byte(c.r), to_byte(c.g), to_byte(c.b), 255};
  for (int y = std::max(0, y0); y < std::min(im.height, y0 + h); ++y)
    for (int x = std::max(0, x0); x < std::min(im.width, x0 + w); ++x)
      std::copy(px, px + 4, im.pixel(x, y));
}

void frame_rect(Image& im, int x0, int y0, int w, int h, Rgb c) {
  fill_rect(im, x0, y0, w, 1, c);
  fill_rect(im, x0, y0 + h - 1, w, 1, c);
  fill_rect(im, x0, y0, 1, h, c);
  fill_rect(im, x0 + w - 1, y0, 1, h, c);
}

constexpr int kMargin = 6;   // left and right of the legend
constexpr int kTick = 4;     // tick length
constexpr int kTickGap = 3;  // tick to label

std::array<double, 5> tick_values(double limit) {
  return {limit, 0.5 * limit, 0.0, -0.5 * limit, -limit};
}

}  // namespace

Rgb diverging(double value, double limit) {
  check_limit(limit);
  const auto c = curv::diverging_color(value, limit);
  return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
}

std::vector<Rgb> diverging_colors(const std::vector<double>& values, double limit, Rgb missing) {
  check_limit(limit);
  std::vector<Rgb> out;
  out.reserve(values.size());
  for (double v : values) out.push_back(std::isnan(v) ? missing : diverging(v, limit));
  return out;
}

std::string tick_label(double v) {
  if (v == 0.0) v = 0.0;  // no "-0"
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

int color_bar_width(const ColorBar& bar) {
  int label = text_width("N/A", bar.text_scale);
  for (double t : tick_values(bar.limit))
    label = std::max(label, text_width(tick_label(t), bar.text_scale));
  const int body = bar.bar_width + 2 + kTick + kTickGap + label;
  return 2 * kMargin + std::max(body, text_width(bar.title, bar.text_scale));
}

BarRect draw_color_bar(Image& image, int x, int y, int height, const ColorBar& bar) {
  check_limit(bar.limit);
  const int s = std::max(1, bar.text_scale);
  const int th = text_height(s);
  const int width = color_bar_width(bar);
  const int swatch =
      th + 8;  // reserved even when unused: every bar of a size has the same gradient
  BarRect r;
  r.x = x + kMargin + 1;
  r.y = y + th + 6 + (th + 1) / 2;
  r.width = bar.bar_width;
  r.height = y + height - (th + 1) / 2 - 2 - swatch - r.y;
  if (r.height < 20 || bar.bar_width < 2)
    throw UsageError("colour bar: " + std::to_string(height) +
                     " pixels are too few for the legend");
  fill_rect(image, x, y, width, height, {1.0, 1.0, 1.0});
  const Rgb black{0.0, 0.0, 0.0};
  draw_text(image, x + (width - text_width(bar.title, s)) / 2, y + 2, bar.title, s, black);
  for (int row = 0; row < r.height; ++row) {
    const double v = bar.limit * (1.0 - 2.0 * (row + 0.5) / r.height);
    fill_rect(image, r.x, r.y + row, r.width, 1, diverging(v, bar.limit));
  }
  frame_rect(image, r.x - 1, r.y - 1, r.width + 2, r.height + 2, black);
  const int tick_x = r.x + r.width + 1;
  for (double t : tick_values(bar.limit)) {
    // The row whose centre shows t (the top and bottom rows for +-limit).
    const double pos = 0.5 * (1.0 - t / bar.limit) * r.height;
    const int row = std::clamp(static_cast<int>(std::floor(pos)), 0, r.height - 1);
    fill_rect(image, tick_x, r.y + row, kTick, 1, black);
    draw_text(image, tick_x + kTick + kTickGap, r.y + row - th / 2, tick_label(t), s, black);
  }
  if (bar.show_missing) {
    const int sy = r.y + r.height + 2 + (th + 1) / 2 + 4;
    fill_rect(image, r.x, sy, r.width, th, kMissingColor);
    frame_rect(image, r.x - 1, sy - 1, r.width + 2, th + 2, black);
    draw_text(image, tick_x + kTick + kTickGap, sy, "N/A", s, black);
  }
  return r;
}

Image with_color_bar(const Image& map, const ColorBar& bar, BarRect* rect) {
  const int w = color_bar_width(bar);
  Image out(map.width + w, map.height);
  for (int y = 0; y < map.height; ++y)
    std::copy(map.pixel(0, y), map.pixel(0, y) + 4 * map.width, out.pixel(0, y));
  const int h = std::max(1, static_cast<int>(std::lround(0.8 * map.height)));
  const BarRect r = draw_color_bar(out, map.width, (map.height - h) / 2, h, bar);
  if (rect) *rect = r;
  return out;
}

}  // namespace curv::render
