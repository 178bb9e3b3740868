#include "curv/segment/palette.h"

#include "curv/core/error.h"

#include <algorithm>
#include <cmath>

namespace curv::segment {

namespace {

constexpr std::array<Rgb, 20> kTable{{
    {230, 25, 75},   {60, 180, 75},   {0, 130, 200},  {255, 225, 25},  {245, 130, 48},
    {145, 30, 180},  {70, 240, 240},  {240, 50, 230}, {150, 200, 40},  {250, 170, 190},
    {0, 128, 128},   {190, 140, 255}, {170, 110, 40}, {255, 250, 160}, {128, 0, 0},
    {120, 255, 190}, {128, 128, 0},   {0, 90, 50},    {0, 0, 128},     {70, 70, 255},
}};

Rgb hsv(double h, double s, double v) {
  const double c = v * s;
  const double hp = std::fmod(h, 1.0) * 6.0;
  const double x = c * (1.0 - std::abs(std::fmod(hp, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hp)) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  const double m = v - c;
  auto u8 = [](double t) {
    return static_cast<unsigned char>(std::lround(std::clamp(t, 0.0, 1.0) * 255.0));
  };
  return {u8(r + m), u8(g + m), u8(b + m)};
}

}  // namespace

Rgb region_color(int label) {
  if (label < 0) throw UsageError("region_color: negative label");
  if (label < static_cast<int>(kTable.size())) return kTable[label];
  const int k = label - static_cast<int>(kTable.size());
  const double golden = 0.6180339887498949;
  const double h = std::fmod(0.11 + golden * k, 1.0);
  static constexpr double kS[3] = {0.85, 0.55, 0.95};
  static constexpr double kV[3] = {0.90, 0.95, 0.65};
  return hsv(h, kS[k % 3], kV[k % 3]);
}

std::vector<Rgb> region_palette(int n) {
  std::vector<Rgb> out;
  for (int i = 0; i < n; ++i) out.push_back(region_color(i));
  return out;
}

std::vector<Rgb> face_colors(const std::vector<int>& labels) {
  std::vector<Rgb> out;
  out.reserve(labels.size());
  for (int l : labels) out.push_back(region_color(l));
  return out;
}

}  // namespace curv::segment
