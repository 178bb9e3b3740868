#include "curv/render/svg.h"

#include "curv/io/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

namespace curv::render {

namespace {

struct Chain {
  LineType type;
  std::vector<Vec3> p;
  std::vector<double> a;
};

// Chains segments [begin, end) (all of one type) through endpoint keys of degree 2.
void chain_type(const std::vector<Segment>& segs, size_t begin, size_t end,
                std::vector<Chain>& out) {
  std::unordered_map<std::int64_t, std::vector<std::pair<size_t, int>>> at;
  for (size_t i = begin; i < end; ++i)
    for (int e = 0; e < 2; ++e)
      if (segs[i].key[e] >= 0) at[segs[i].key[e]].push_back({i, e});
  const auto open = [&](size_t i, int e) {
    const std::int64_t k = segs[i].key[e];
    return k < 0 || at[k].size() != 2;
  };
  std::vector<unsigned char> used(end - begin, 0);
  const auto walk = [&](size_t s, int e_in) {
    Chain c;
    c.type = segs[s].type;
    c.p.push_back(segs[s].p[e_in]);
    c.a.push_back(segs[s].alpha[e_in]);
    for (;;) {
      used[s - begin] = 1;
      const int e_out = 1 - e_in;
      c.p.push_back(segs[s].p[e_out]);
      c.a.push_back(segs[s].alpha[e_out]);
      if (open(s, e_out)) break;
      const auto& ends = at[segs[s].key[e_out]];
      const auto next = ends[0].first == s && ends[0].second == e_out ? ends[1] : ends[0];
      if (used[next.first - begin]) break;
      s = next.first;
      e_in = next.second;
    }
    out.push_back(std::move(c));
  };
  for (size_t i = begin; i < end; ++i) {
    if (used[i - begin]) continue;
    if (open(i, 0))
      walk(i, 0);
    else if (open(i, 1))
      walk(i, 1);
  }
  for (size_t i = begin; i < end; ++i)  // what is left are closed loops
    if (!used[i - begin]) walk(i, 0);
}

}  // namespace

std::vector<Polyline> visible_polylines(const LineSet& lines, const Camera& camera,
                                        const DrawResult& drawn) {
  std::vector<Chain> chains;
  const auto& segs = lines.segments;
  for (size_t b = 0; b < segs.size();) {
    size_t e = b;
    while (e < segs.size() && segs[e].type == segs[b].type) ++e;
    chain_type(segs, b, e, chains);
    b = e;
  }
  const int W = camera.width, H = camera.height;
  const int SW = drawn.depth_width, SH = drawn.depth_height;
  const double sx = W > 0 ? static_cast<double>(SW) / W : 1.0;
  const double sy = H > 0 ? static_cast<double>(SH) / H : 1.0;
  const Eigen::Matrix4d pv = camera.projection_matrix() * camera.view_matrix();
  const auto project = [&](const Vec3& p) {
    const Eigen::Vector4d c = pv * p.homogeneous();
    if (!(c.w() > 0.0)) return Vec3(-1e300, -1e300, 2.0);
    const double iw = 1.0 / c.w();
    return Vec3(0.5 * (c.x() * iw + 1.0) * W, 0.5 * (1.0 - c.y() * iw) * H,
                0.5 * (c.z() * iw + 1.0));
  };
  const auto visible = [&](const Vec3& q) {
    if (!(q.x() >= 0.0 && q.y() >= 0.0 && q.x() < W && q.y() < H && q.z() >= 0.0 && q.z() <= 1.0))
      return false;
    const int ix = std::min(SW - 1, static_cast<int>(q.x() * sx));
    const int iy = std::min(SH - 1, static_cast<int>(q.y() * sy));
    return q.z() <= static_cast<double>(drawn.depth[static_cast<size_t>(iy) * SW + ix]) + 1e-6;
  };
  constexpr double kAlphaStep = 1.0 / 8.0;
  std::vector<Polyline> out;
  for (const Chain& c : chains) {
    Polyline cur;
    cur.type = c.type;
    double asum = 0.0;
    int an = 0, level = -1;
    bool has_pending = false;  // last visible sample, not yet emitted
    Eigen::Vector2d pending = Eigen::Vector2d::Zero();
    const auto flush = [&]() {
      if (has_pending) cur.points.push_back(pending);
      has_pending = false;
      if (cur.points.size() >= 2) {
        cur.alpha = an ? asum / an : 1.0;
        out.push_back(cur);
      }
      cur.points.clear();
      asum = 0.0;
      an = 0;
      level = -1;
    };
    for (size_t i = 0; i + 1 < c.p.size(); ++i) {
      const Vec3 q0 = project(c.p[i]), q1 = project(c.p[i + 1]);
      const double len = (q1.head<2>() - q0.head<2>()).norm();
      const int m =
          std::isfinite(len) ? std::clamp(static_cast<int>(std::ceil(2.0 * len)), 1, 100000) : 1;
      for (int k = (i == 0 ? 0 : 1); k <= m; ++k) {
        const double t = static_cast<double>(k) / m;
        const Vec3 p = (1.0 - t) * c.p[i] + t * c.p[i + 1];
        const double a = (1.0 - t) * c.a[i] + t * c.a[i + 1];
        const Vec3 q = project(p);
        if (!visible(q) || a <= 0.0) {
          flush();
          continue;
        }
        const Eigen::Vector2d q2 = q.head<2>();
        const int lv = std::min(7, static_cast<int>(std::floor(a / kAlphaStep)));
        if (level >= 0 && lv != level) {  // opacity changed: end the piece here, start anew
          has_pending = false;
          cur.points.push_back(q2);
          flush();
        }
        level = lv;
        asum += a;
        ++an;
        if (cur.points.empty() || k == m) {  // run start or chain vertex
          cur.points.push_back(q2);
          has_pending = false;
        } else {
          pending = q2;
          has_pending = true;
        }
      }
    }
    flush();
  }
  return out;
}

void write_svg(const std::string& path, const std::vector<Polyline>& polylines, int width,
               int height, const DrawOptions& options) {
  std::string s;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" "
                "viewBox=\"0 0 %d %d\">\n",
                width, height, width, height);
  s += buf;
  const auto hex = [](const Rgb& c) {
    char h[8];
    std::snprintf(h, sizeof h, "#%02x%02x%02x", to_byte(c.r), to_byte(c.g), to_byte(c.b));
    return std::string(h);
  };
  s += "<rect width=\"100%\" height=\"100%\" fill=\"" + hex(options.background) + "\"/>\n";
  for (int t = 0; t < kLineTypeCount; ++t) {
    const LineType lt = static_cast<LineType>(t);
    bool any = false;
    for (const Polyline& p : polylines) any = any || p.type == lt;
    if (!any) continue;
    std::snprintf(buf, sizeof buf,
                  "<g id=\"%s\" fill=\"none\" stroke=\"%s\" stroke-width=\"%.3g\" "
                  "stroke-linecap=\"round\" stroke-linejoin=\"round\">\n",
                  std::string(name_of(lt)).c_str(),
                  hex(options.colored ? line_color(lt) : options.ink).c_str(), options.line_width);
    s += buf;
    for (const Polyline& p : polylines) {
      if (p.type != lt) continue;
      s += "<polyline";
      if (p.alpha < 1.0) {
        std::snprintf(buf, sizeof buf, " stroke-opacity=\"%.3f\"", p.alpha);
        s += buf;
      }
      s += " points=\"";
      for (size_t i = 0; i < p.points.size(); ++i) {
        std::snprintf(buf, sizeof buf, "%s%.2f,%.2f", i ? " " : "", p.points[i].x(),
                      p.points[i].y());
        s += buf;
      }
      s += "\"/>\n";
    }
    s += "</g>\n";
  }
  s += "</svg>\n";
  write_file_atomically(path, s);
}

}  // namespace curv::render
