#include "curv/render/lines.h"

#include "curv/core/error.h"
#include "curv/core/parallel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

namespace curv::render {

std::string_view name_of(LineType t) {
  switch (t) {
    case LineType::contour: return "contours";
    case LineType::suggestive: return "suggestive";
    case LineType::ridge: return "ridges";
    case LineType::valley: return "valleys";
    case LineType::apparent: return "apparent";
    case LineType::boundary: return "boundaries";
  }
  return "unknown";
}

LineType parse_line_type(std::string_view name) {
  for (int i = 0; i < kLineTypeCount; ++i) {
    const auto t = static_cast<LineType>(i);
    const std::string_view n = name_of(t);
    if (name == n) return t;
  }
  if (name == "contour") return LineType::contour;
  if (name == "suggestive-contours" || name == "sc") return LineType::suggestive;
  if (name == "ridge") return LineType::ridge;
  if (name == "valley") return LineType::valley;
  if (name == "boundary") return LineType::boundary;
  throw UsageError("unknown line type '" + std::string(name) +
                   "' (known: contours, suggestive, ridges, valleys, apparent, boundaries)");
}

VertexView vertex_view(const Vec3& p, const Vec3& n, const VertexCurvature& c, const Vec3& eye) {
  VertexView out;
  Vec3 v = eye - p;
  const double len = v.norm();
  if (!(len > 0.0)) return out;
  v /= len;
  out.ndotv = v.dot(n);
  const double u = v.dot(c.d1), w = v.dot(c.d2);
  const double u2 = u * u, w2 = w * w, s2 = u2 + w2;
  out.kr = c.k1 * u2 + c.k2 * w2;
  if (!(s2 > 1e-24)) return out;  // view along the normal: D undefined, 0
  const auto& C = c.dcurv;
  const double cwww = u2 * (u * C[0] + 3.0 * w * C[1]) + w2 * (3.0 * u * C[2] + w * C[3]);
  const double tau = (c.k2 - c.k1) * u * w / s2;
  out.D = cwww / s2 - 2.0 * out.ndotv * tau * tau;
  return out;
}

ViewFields view_fields(const std::vector<Vec3>& positions, const std::vector<Vec3>& normals,
                       const CurvatureField& field, const Vec3& eye, int threads) {
  const int n = static_cast<int>(positions.size());
  if (static_cast<int>(normals.size()) != n || field.size() != n)
    throw UsageError(
        "view_fields: positions, normals and curvature must have one entry per vertex");
  ViewFields f;
  f.ndotv.assign(n, 0.0);
  f.kr.assign(n, 0.0);
  f.D.assign(n, 0.0);
  f.valid.assign(n, 0);
  parallel_for(n, threads, 8192, [&](int b, int e) {
    for (int i = b; i < e; ++i) {
      const VertexCurvature& c = field.vertices[i];
      const Vec3& nn = normals[i];
      const bool normal_ok = nn.allFinite() && nn.squaredNorm() > 0.0;
      if (normal_ok) {
        Vec3 v = eye - positions[i];
        const double len = v.norm();
        if (len > 0.0) f.ndotv[i] = v.dot(nn) / len;
      }
      if (!normal_ok || !status_has_estimate(c.status)) continue;
      const VertexView vv = vertex_view(positions[i], nn, c, eye);
      if (!std::isfinite(vv.kr) || !std::isfinite(vv.D)) continue;
      f.kr[i] = vv.kr;
      f.D[i] = vv.D;
      f.valid[i] = 1;
    }
  });
  return f;
}

ApparentVertex apparent_curvature(const Vec3& p, const VertexCurvature& c, const Vec3& eye) {
  ApparentVertex out;
  Vec3 v = eye - p;
  const double len = v.norm();
  if (!(len > 0.0)) return out;
  v /= len;
  double u = v.dot(c.d1), w = v.dot(c.d2);
  double s2 = u * u + w * w;
  // At the contour P^-1 is singular: shorten (u, w) so that cos^2 theta >= kApparentMinCos^2,
  // which keeps G = I - (u, w)^T (u, w) consistent with det G = cos^2 theta.
  const double smax = 1.0 - kApparentMinCos * kApparentMinCos;
  if (s2 > smax) {
    const double scale = std::sqrt(smax / s2);
    u *= scale;
    w *= scale;
    s2 = smax;
  }
  const double c2 = 1.0 - s2;
  out.cos_theta = std::sqrt(c2);
  const double a = c.k1 * c.k1, b = c.k2 * c.k2;  // S^2 = diag(k1^2, k2^2)
  const double g11 = 1.0 - u * u, g12 = -u * w, g22 = 1.0 - w * w;
  // det(S^2 - l G) = a b - l (a g22 + b g11) + l^2 c2: the largest root.
  const double B = a * g22 + b * g11;
  const double disc = std::max(B * B - 4.0 * c2 * a * b, 0.0);
  const double lam = (B + std::sqrt(disc)) / (2.0 * c2);
  out.q1 = std::sqrt(lam);
  // Null vector of S^2 - lam G from whichever row is better conditioned.
  const Eigen::Vector2d x1(lam * g12, a - lam * g11), x2(b - lam * g22, lam * g12);
  Eigen::Vector2d x = x1.squaredNorm() >= x2.squaredNorm() ? x1 : x2;
  const double scale = lam + a + b;
  if (!(x.squaredNorm() > 1e-20 * scale * scale)) x = Eigen::Vector2d(1.0, 0.0);  // isotropic
  const double gx = g11 * x.x() * x.x() + 2.0 * g12 * x.x() * x.y() + g22 * x.y() * x.y();
  x /= std::sqrt(gx);  // unit length in the image
  out.t1 = x.x() * c.d1 + x.y() * c.d2;
  return out;
}

ApparentFields apparent_fields(const Surface& mesh, const MeshTopology& topology,
                               const ViewFields& fields, const CurvatureField& field,
                               const Vec3& eye, int threads) {
  const int n = mesh.num_vertices();
  if (field.size() != n || topology.num_vertices() != n ||
      static_cast<int>(fields.valid.size()) != n)
    throw UsageError("apparent_fields: mesh, topology, view fields and curvature must match");
  ApparentFields af;
  af.q1.assign(n, 0.0);
  af.t1.assign(n, Vec3::Zero());
  af.Dt1q1.assign(n, 0.0);
  af.valid.assign(n, 0);
  std::vector<std::uint8_t> have_q(n, 0);
  const auto& P = mesh.positions;
  parallel_for(n, threads, 8192, [&](int b, int e) {
    for (int i = b; i < e; ++i) {
      if (!fields.valid[i]) continue;
      const ApparentVertex av = apparent_curvature(P[i], field.vertices[i], eye);
      if (!std::isfinite(av.q1) || !av.t1.allFinite()) continue;
      af.q1[i] = av.q1;
      af.t1[i] = av.t1;
      have_q[i] = 1;
    }
  });
  parallel_for(n, threads, 8192, [&](int b, int e) {
    for (int i = b; i < e; ++i) {
      if (!have_q[i]) continue;
      const Vec3& d1 = field.vertices[i].d1;
      const Vec3& d2 = field.vertices[i].d2;
      double m00 = 0, m01 = 0, m11 = 0, r0 = 0, r1 = 0;
      for (int j : topology.vertex_neighbors(i)) {
        if (!have_q[j]) continue;
        const Vec3 d = P[j] - P[i];
        const double x = d.dot(d1), y = d.dot(d2), dq = af.q1[j] - af.q1[i];
        m00 += x * x;
        m01 += x * y;
        m11 += y * y;
        r0 += x * dq;
        r1 += y * dq;
      }
      const double det = m00 * m11 - m01 * m01, tr = m00 + m11;
      if (!(det > 1e-10 * tr * tr)) continue;  // fewer than two independent directions
      const double g0 = (m11 * r0 - m01 * r1) / det, g1 = (m00 * r1 - m01 * r0) / det;
      const double D = g0 * af.t1[i].dot(d1) + g1 * af.t1[i].dot(d2);
      if (!std::isfinite(D)) continue;
      af.Dt1q1[i] = D;
      af.valid[i] = 1;
    }
  });
  return af;
}

double feature_size(const CurvatureField& field, const BoundingSphere& sphere) {
  if (!(sphere.radius > 0.0) || !std::isfinite(sphere.radius))
    throw UsageError("feature size: the bounding sphere's radius must be positive");
  const double cap = 0.05 * sphere.radius;
  const int nv = field.size();
  if (nv == 0) return cap;
  const int nsamp = std::min(nv, 500);
  std::vector<double> samples;
  samples.reserve(2 * static_cast<size_t>(nsamp));
  std::uint32_t x = 0;
  for (int i = 0; i < nsamp; ++i) {
    x = 1664525u * x + 1013904223u;
    const VertexCurvature& c = field.vertices[x % static_cast<std::uint32_t>(nv)];
    if (!status_has_estimate(c.status) || !std::isfinite(c.k1) || !std::isfinite(c.k2)) continue;
    samples.push_back(std::abs(c.k1));
    samples.push_back(std::abs(c.k2));
  }
  if (samples.empty()) return cap;
  const size_t which = static_cast<size_t>(0.1 * static_cast<double>(samples.size()));
  std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(which),
                   samples.end());
  const double k10 = samples[which];
  if (!(k10 > 0.0)) return cap;
  return std::min(0.01 / k10, cap);
}

namespace {

// Output of one chunk of faces, one vector per type.
using PerType = std::array<std::vector<Segment>, kLineTypeCount>;

struct Ctx {
  const Surface& mesh;
  const MeshTopology& topo;
  const ViewFields& f;
  const CurvatureField& field;
  const LineOptions& opt;
  std::int64_t nedges, nfaces;
  double T = 0, F = 0, rv = 0, ar = 0, A = 0;
};

inline Vec3 lerp(const Vec3& a, const Vec3& b, double t) { return (1.0 - t) * a + t * b; }
inline double lerp(double a, double b, double t) { return (1.0 - t) * a + t * b; }

// Alpha of a line point from its test numerator and denominator (rtsc: num / (den fade + num)).
inline double test_alpha(double num, double den, double fade, bool faded) {
  if (!faded) return 1.0;
  const double q = den * fade + num;
  if (!(q != 0.0)) return num == 0.0 ? 0.0 : 1.0;
  const double a = num / q;
  return std::clamp(std::isfinite(a) ? a : 1.0, 0.0, 1.0);
}

// Zero set of the corner values `val` on face f (corners c), where the test num/den >= 0 (den
// null: 1), clipped where the interpolated numerator or denominator changes sign. rtsc's
// draw_face_isoline(2).
using Corners = std::array<double, 3>;
void face_isoline(const Ctx& ctx, int f, const Face& c, const Corners& val, const Corners* num,
                  const Corners* den, double fade, bool faded, LineType type,
                  std::vector<Segment>& out) {
  const double f0 = val[0], f1 = val[1], f2 = val[2];
  if (!((f0 > 0.0 || f1 > 0.0 || f2 > 0.0) && (f0 < 0.0 || f1 < 0.0 || f2 < 0.0))) return;
  if (num) {  // quick reject: the test fails at all three vertices
    const auto& N = *num;
    if (!den) {
      if (N[0] <= 0.0 && N[1] <= 0.0 && N[2] <= 0.0) return;
    } else {
      const auto& Dn = *den;
      if (N[0] <= 0.0 && Dn[0] >= 0.0 && N[1] <= 0.0 && Dn[1] >= 0.0 && N[2] <= 0.0 && Dn[2] >= 0.0)
        return;
      if (N[0] >= 0.0 && Dn[0] <= 0.0 && N[1] >= 0.0 && Dn[1] <= 0.0 && N[2] >= 0.0 && Dn[2] <= 0.0)
        return;
    }
  }
  // The corner whose value has the sign the other two do not.
  int lone = -1;
  for (int i = 0; i < 3 && lone < 0; ++i) {
    const double a = val[i], b = val[(i + 1) % 3], d = val[(i + 2) % 3];
    if ((a < 0.0 && b >= 0.0 && d >= 0.0) || (a > 0.0 && b <= 0.0 && d <= 0.0)) lone = i;
  }
  if (lone < 0) return;
  const int i0 = lone, i1 = (lone + 1) % 3, i2 = (lone + 2) % 3;
  const auto& fe = ctx.topo.face_edges(f);
  const std::int64_t key1 = fe[i2];  // edge (v0, v1)
  const std::int64_t key2 = fe[i1];  // edge (v0, v2)
  const double w10 = val[i0] / (val[i0] - val[i1]);
  const double w20 = val[i0] / (val[i0] - val[i2]);
  const auto& P = ctx.mesh.positions;
  const Vec3 p1 = lerp(P[c[i0]], P[c[i1]], w10), p2 = lerp(P[c[i0]], P[c[i2]], w20);

  Segment s;
  s.face = f;
  s.type = type;
  if (!num) {
    s.p = {p1, p2};
    s.key = {key1, key2};
    out.push_back(s);
    return;
  }
  const double n1 = lerp((*num)[i0], (*num)[i1], w10), n2 = lerp((*num)[i0], (*num)[i2], w20);
  const double d1 = den ? lerp((*den)[i0], (*den)[i1], w10) : 1.0;
  const double d2 = den ? lerp((*den)[i0], (*den)[i2], w20) : 1.0;
  // Break points: the ends and the zeros of the numerator and of the denominator.
  double t[4] = {0.0, 0.0, 0.0, 1.0};
  int nt = 1;
  if ((n1 >= 0.0) != (n2 >= 0.0)) t[nt++] = n1 / (n1 - n2);
  if ((d1 >= 0.0) != (d2 >= 0.0)) t[nt++] = d1 / (d1 - d2);
  t[nt++] = 1.0;
  if (nt == 4 && t[2] < t[1]) std::swap(t[1], t[2]);
  for (int k = 0; k + 1 < nt; ++k) {
    const double ta = t[k], tb = t[k + 1];
    if (!(tb > ta)) continue;
    const double tm = 0.5 * (ta + tb);
    const double nm = lerp(n1, n2, tm), dm = lerp(d1, d2, tm);
    if ((nm >= 0.0) != (dm >= 0.0)) continue;  // test fails on this piece
    Segment piece = s;
    piece.p = {lerp(p1, p2, ta), lerp(p1, p2, tb)};
    piece.alpha = {test_alpha(lerp(n1, n2, ta), lerp(d1, d2, ta), fade, faded),
                   test_alpha(lerp(n1, n2, tb), lerp(d1, d2, tb), fade, faded)};
    piece.key = {ta == 0.0 ? key1 : -1, tb == 1.0 ? key2 : -1};
    out.push_back(piece);
  }
}

// The same on per-vertex fields.
void face_isoline(const Ctx& ctx, int f, const Face& c, const std::vector<double>& val,
                  const std::vector<double>* num, const std::vector<double>* den, double fade,
                  bool faded, LineType type, std::vector<Segment>& out) {
  const auto at = [&](const std::vector<double>& x) { return Corners{x[c[0]], x[c[1]], x[c[2]]}; };
  const Corners v = at(val);
  Corners n{}, d{};
  if (num) n = at(*num);
  if (den) d = at(*den);
  face_isoline(ctx, f, c, v, num ? &n : nullptr, den ? &d : nullptr, fade, faded, type, out);
}

// Apparent ridges on face f (see extract_lines()).
void face_apparent(const Ctx& ctx, int f, const Face& c, const ApparentFields& af,
                   std::vector<Segment>& out) {
  const auto& nv = ctx.f.ndotv;
  if (nv[c[0]] <= 0.0 && nv[c[1]] <= 0.0 && nv[c[2]] <= 0.0) return;
  if (!af.valid[c[0]] || !af.valid[c[1]] || !af.valid[c[2]]) return;
  // Quick reject: q1 below the threshold at all three corners.
  if (af.q1[c[0]] <= ctx.ar && af.q1[c[1]] <= ctx.ar && af.q1[c[2]] <= ctx.ar) return;
  std::array<Vec3, 3> t;
  Corners D, num;
  for (int i = 0; i < 3; ++i) {
    t[i] = af.t1[c[i]];
    D[i] = af.Dt1q1[c[i]];
    num[i] = af.q1[c[i]] - ctx.ar;
    if (i > 0 && t[i].dot(t[0]) < 0.0) {  // orient along the first corner's t1
      t[i] = -t[i];
      D[i] = -D[i];
    }
  }
  if (!((D[0] > 0.0 || D[1] > 0.0 || D[2] > 0.0) && (D[0] < 0.0 || D[1] < 0.0 || D[2] < 0.0)))
    return;
  if (ctx.opt.ridge_test) {
    // A maximum of q1 along t1: Dt1 q1 decreases along t1. The gradient of the linear
    // interpolant of D on the face: sum D_i (n x e_i) / (2 area), e_i the edge opposite corner i
    // (counter-clockwise); the factor 1 / (2 area) does not change the sign.
    const auto& P = ctx.mesh.positions;
    const Vec3 nf = (P[c[1]] - P[c[0]]).cross(P[c[2]] - P[c[0]]);
    Vec3 g = Vec3::Zero();
    for (int i = 0; i < 3; ++i) g += D[i] * nf.cross(P[c[(i + 2) % 3]] - P[c[(i + 1) % 3]]);
    if (!(g.dot(t[0] + t[1] + t[2]) < 0.0)) return;
  }
  face_isoline(ctx, f, c, D, &num, nullptr, ctx.A, ctx.opt.fade, LineType::apparent, out);
}

// Per-vertex data of the largest-magnitude curvature for ridges (k1 > 0) and valleys (k2 < 0).
struct RidgeVertex {
  double k = 0.0;  // the curvature (signed)
  double e = 0.0;  // its derivative along its direction (C111 or C222)
  Vec3 dir = Vec3::Zero();
};

// rtsc's draw_segment_ridge: a piece between the crossings on edges (v0, v1) and (v1, v2), or
// from the first to the face centre.
void ridge_segment(const Ctx& ctx, int f, int i0, int i1, int i2, const Face& c,
                   const std::array<RidgeVertex, 3>& rv, bool to_center, LineType type,
                   std::vector<Segment>& out) {
  const auto& P = ctx.mesh.positions;
  const auto& fe = ctx.topo.face_edges(f);
  const double thresh = ctx.rv;
  const auto wcross = [](double ea, double eb) {
    const double s = std::abs(ea) + std::abs(eb);
    return s > 0.0 ? std::abs(ea) / s : 0.5;
  };
  const double w10 = wcross(rv[i0].e, rv[i1].e);
  const Vec3 p01 = lerp(P[c[i0]], P[c[i1]], w10);
  double k01 = std::abs(lerp(rv[i0].k, rv[i1].k, w10));
  Vec3 p12;
  double k12;
  std::int64_t key12;
  if (to_center) {
    p12 = (P[c[0]] + P[c[1]] + P[c[2]]) / 3.0;
    k12 = std::abs(rv[0].k + rv[1].k + rv[2].k) / 3.0;
    key12 = ctx.nedges + f;
  } else {
    const double w21 = wcross(rv[i1].e, rv[i2].e);
    p12 = lerp(P[c[i1]], P[c[i2]], w21);
    k12 = std::abs(lerp(rv[i1].k, rv[i2].k, w21));
    key12 = fe[i0];  // edge (i1, i2) is opposite corner i0
  }
  k01 = std::max(k01 - thresh, 0.0);
  k12 = std::max(k12 - thresh, 0.0);
  if (k01 == 0.0 && k12 == 0.0) return;
  Segment s;
  s.face = f;
  s.type = type;
  s.p = {p01, p12};
  s.key = {static_cast<std::int64_t>(fe[i2]), key12};  // edge (i0, i1) is opposite corner i2
  if (ctx.opt.fade && thresh > 0.0) s.alpha = {k01 / (k01 + thresh), k12 / (k12 + thresh)};
  out.push_back(s);
}

// rtsc's draw_face_ridges (Ohtake et al. 2004) in curv's signed convention.
void face_ridges(const Ctx& ctx, int f, const Face& c, bool ridge, std::vector<Segment>& out) {
  const auto& f_ = ctx.f;
  if (f_.ndotv[c[0]] <= 0.0 && f_.ndotv[c[1]] <= 0.0 && f_.ndotv[c[2]] <= 0.0) return;
  std::array<RidgeVertex, 3> rv;
  for (int i = 0; i < 3; ++i) {
    const VertexCurvature& vc = ctx.field.vertices[c[i]];
    const bool k1_major = vc.k1 >= -vc.k2;  // |k1| >= |k2|
    if (ridge) {
      if (!k1_major || !(vc.k1 > 0.0)) return;
      rv[i] = {vc.k1, vc.dcurv[0], vc.d1};
    } else {
      if (k1_major || !(vc.k2 < 0.0)) return;
      rv[i] = {vc.k2, vc.dcurv[3], vc.d2};
    }
  }
  const double sgn = ridge ? 1.0 : -1.0;
  Vec3 tmax[3];
  for (int i = 0; i < 3; ++i) tmax[i] = sgn * rv[i].e * rv[i].dir;
  bool z01 = tmax[0].dot(tmax[1]) <= 0.0;
  bool z12 = tmax[1].dot(tmax[2]) <= 0.0;
  bool z20 = tmax[2].dot(tmax[0]) <= 0.0;
  if (z01 + z12 + z20 < 2) return;
  if (ctx.opt.ridge_test) {
    const auto& P = ctx.mesh.positions;
    const Vec3 &p0 = P[c[0]], &p1 = P[c[1]], &p2 = P[c[2]];
    z01 = z01 && (tmax[0].dot(p1 - p0) >= 0.0 || tmax[1].dot(p1 - p0) <= 0.0);
    z12 = z12 && (tmax[1].dot(p2 - p1) >= 0.0 || tmax[2].dot(p2 - p1) <= 0.0);
    z20 = z20 && (tmax[2].dot(p0 - p2) >= 0.0 || tmax[0].dot(p0 - p2) <= 0.0);
    if (z01 + z12 + z20 < 2) return;
  }
  const LineType type = ridge ? LineType::ridge : LineType::valley;
  if (!z01) {
    ridge_segment(ctx, f, 1, 2, 0, c, rv, false, type, out);
  } else if (!z12) {
    ridge_segment(ctx, f, 2, 0, 1, c, rv, false, type, out);
  } else if (!z20) {
    ridge_segment(ctx, f, 0, 1, 2, c, rv, false, type, out);
  } else {
    ridge_segment(ctx, f, 1, 2, 0, c, rv, true, type, out);
    ridge_segment(ctx, f, 2, 0, 1, c, rv, true, type, out);
    ridge_segment(ctx, f, 0, 1, 2, c, rv, true, type, out);
  }
}

}  // namespace

LineSet extract_lines(const Surface& mesh, const MeshTopology& topology, const ViewFields& fields,
                      const CurvatureField& field, const LineOptions& opt,
                      const ApparentFields* apparent) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  if (!mesh.is_mesh()) throw UsageError("line drawings need a triangle mesh");
  if (static_cast<int>(fields.ndotv.size()) != nv || static_cast<int>(fields.kr.size()) != nv ||
      static_cast<int>(fields.D.size()) != nv || static_cast<int>(fields.valid.size()) != nv ||
      field.size() != nv || topology.num_vertices() != nv)
    throw UsageError("extract_lines: fields, curvature and topology must match the mesh");
  const bool want_sc = opt.enabled[static_cast<int>(LineType::suggestive)];
  const bool want_r = opt.enabled[static_cast<int>(LineType::ridge)];
  const bool want_v = opt.enabled[static_cast<int>(LineType::valley)];
  const bool want_ar = opt.enabled[static_cast<int>(LineType::apparent)];
  if ((want_sc || want_r || want_v || want_ar) &&
      !(opt.feature_size > 0.0 && std::isfinite(opt.feature_size)))
    throw UsageError(
        "suggestive contours, ridges, valleys and apparent ridges need a positive feature size");
  if (want_ar) {
    if (!apparent) throw UsageError("apparent ridges need the apparent-ridge fields");
    if (static_cast<int>(apparent->q1.size()) != nv ||
        static_cast<int>(apparent->t1.size()) != nv ||
        static_cast<int>(apparent->Dt1q1.size()) != nv ||
        static_cast<int>(apparent->valid.size()) != nv)
      throw UsageError("extract_lines: the apparent-ridge fields must match the mesh");
  }
  if ((want_sc || want_r || want_v) && !field.has_derivatives)
    throw UsageError("suggestive contours, ridges and valleys need the curvature derivatives");
  if (!(opt.sc_threshold >= 0.0) || !(opt.sc_fade >= 0.0) || !(opt.rv_threshold >= 0.0) ||
      !(opt.ar_threshold >= 0.0) || !(opt.ar_fade >= 0.0))
    throw UsageError("line thresholds must be non-negative");

  Ctx ctx{mesh, topology, fields, field, opt, topology.num_edges(), nf};
  const double fs2 = opt.feature_size * opt.feature_size;
  if (want_sc) {
    ctx.T = opt.sc_threshold / fs2;
    ctx.F = opt.sc_fade / fs2;
  }
  if (want_r || want_v) ctx.rv = opt.rv_threshold / opt.feature_size;
  if (want_ar) {
    ctx.ar = opt.ar_threshold / opt.feature_size;
    ctx.A = opt.ar_fade / opt.feature_size;
  }

  // The suggestive-contour test numerator D - T n.v (rtsc's sctest_num).
  std::vector<double> scnum;
  if (want_sc) {
    scnum.resize(nv);
    for (int i = 0; i < nv; ++i) scnum[i] = fields.D[i] - ctx.T * fields.ndotv[i];
  }

  constexpr int kChunk = 4096;
  const int nchunks = (nf + kChunk - 1) / kChunk;
  std::vector<PerType> parts(static_cast<size_t>(nchunks));
  const auto& faces = mesh.faces;
  const auto& edges = topology.edges();
  parallel_for(nf, opt.threads, kChunk, [&](int b, int e) {
    PerType& out = parts[static_cast<size_t>(b / kChunk)];
    for (int f = b; f < e; ++f) {
      const Face& c = faces[f];
      if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
      if (opt.enabled[static_cast<int>(LineType::boundary)]) {
        const auto& fe = topology.face_edges(f);
        for (int i = 0; i < 3; ++i) {
          if (fe[i] < 0 || edges[fe[i]].face_count != 1) continue;
          Segment s;
          s.type = LineType::boundary;
          s.face = f;
          const int a = c[(i + 1) % 3], bb = c[(i + 2) % 3];
          s.p = {mesh.positions[a], mesh.positions[bb]};
          s.key = {ctx.nedges + ctx.nfaces + a, ctx.nedges + ctx.nfaces + bb};
          out[static_cast<int>(LineType::boundary)].push_back(s);
        }
      }
      if (!fields.valid[c[0]] || !fields.valid[c[1]] || !fields.valid[c[2]]) {
        // Contours need only n.v: usable when the normals are (kr trimming needs curvature).
        const bool normals_ok =
            fields.ndotv[c[0]] != 0.0 || fields.ndotv[c[1]] != 0.0 || fields.ndotv[c[2]] != 0.0;
        if (opt.enabled[0] && !opt.trim_contours && normals_ok)
          face_isoline(ctx, f, c, fields.ndotv, nullptr, nullptr, 0.0, false, LineType::contour,
                       out[0]);
        continue;
      }
      if (opt.enabled[static_cast<int>(LineType::contour)])
        face_isoline(ctx, f, c, fields.ndotv, opt.trim_contours ? &fields.kr : nullptr, nullptr,
                     0.0, false, LineType::contour, out[static_cast<int>(LineType::contour)]);
      if (want_sc) {
        if (!(fields.ndotv[c[0]] <= 0.0 && fields.ndotv[c[1]] <= 0.0 && fields.ndotv[c[2]] <= 0.0))
          face_isoline(ctx, f, c, fields.kr, &scnum, &fields.ndotv, ctx.F, opt.fade,
                       LineType::suggestive, out[static_cast<int>(LineType::suggestive)]);
      }
      if (want_r) face_ridges(ctx, f, c, true, out[static_cast<int>(LineType::ridge)]);
      if (want_v) face_ridges(ctx, f, c, false, out[static_cast<int>(LineType::valley)]);
      if (want_ar) face_apparent(ctx, f, c, *apparent, out[static_cast<int>(LineType::apparent)]);
    }
  });

  LineSet set;
  for (int t = 0; t < kLineTypeCount; ++t) {
    for (const PerType& part : parts) {
      for (const Segment& s : part[t]) {
        set.segments.push_back(s);
        ++set.count[t];
        set.length[t] += (s.p[1] - s.p[0]).norm();
      }
    }
  }
  return set;
}

}  // namespace curv::render
