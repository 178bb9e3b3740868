#include "curv/render/draw.h"

#include "curv/core/error.h"
#include "curv/render/gl.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace curv::render {

Shading parse_shading(std::string_view name) {
  if (name == "none") return Shading::none;
  if (name == "lambert") return Shading::lambert;
  if (name == "toon") return Shading::toon;
  throw UsageError("unknown shading '" + std::string(name) + "' (known: none, lambert, toon)");
}

std::string_view name_of(Shading s) {
  switch (s) {
    case Shading::none: return "none";
    case Shading::lambert: return "lambert";
    case Shading::toon: return "toon";
  }
  return "unknown";
}

Rgb line_color(LineType t) {
  switch (t) {
    case LineType::contour: return {0.0, 0.6, 0.0};
    case LineType::suggestive: return {0.0, 0.0, 0.8};
    case LineType::ridge: return {0.8, 0.0, 0.0};
    case LineType::valley: return {0.85, 0.55, 0.0};
    case LineType::apparent: return {0.4, 0.4, 0.0};
    case LineType::boundary: return {0.0, 0.0, 0.0};
  }
  return {0.0, 0.0, 0.0};
}

namespace {

const char* kMeshVS = R"(#version 450 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec3 a_col;
uniform mat4 u_mvp;
uniform vec3 u_eye;
out vec3 v_nrm;
out vec3 v_toeye;
out vec3 v_pos;
out vec3 v_col;
void main() {
  v_nrm = a_nrm;
  v_col = a_col;
  v_toeye = u_eye - a_pos;
  v_pos = a_pos;
  gl_Position = u_mvp * vec4(a_pos, 1.0);
}
)";

const char* kMeshFS = R"(#version 450 core
in vec3 v_nrm;
in vec3 v_toeye;
in vec3 v_pos;
in vec3 v_col;
uniform int u_shading;
uniform vec3 u_color;
uniform int u_face_colors;  // 1: base colour per triangle from the buffer below
uniform int u_flat;         // 1: the triangle's own normal instead of the interpolated one
uniform int u_vertex_colors;  // 1: base colour interpolated from the vertices (attribute 2)
layout(std430, binding = 0) readonly buffer FaceColors { vec4 face_color[]; };
layout(location = 0) out vec4 o_color;
void main() {
  float shade = 1.0;
  vec3 nrm = v_nrm;
  if (u_flat != 0) {
    nrm = cross(dFdx(v_pos), dFdy(v_pos));
    if (dot(nrm, v_toeye) < 0.0) nrm = -nrm;
  }
  if (u_shading != 0) {
    float len_n = length(nrm);
    float ndl = len_n > 0.0 ? max(dot(nrm / len_n, normalize(v_toeye)), 0.0) : 0.0;
    if (u_shading == 1) {
      shade = 0.2 + 0.8 * ndl;
    } else {
      shade = ndl > 0.6 ? 1.0 : (ndl > 0.25 ? 0.75 : 0.5);
    }
  }
  vec3 base = u_face_colors != 0 ? face_color[gl_PrimitiveID].rgb : u_color;
  if (u_vertex_colors != 0) base = v_col;
  o_color = vec4(base * shade, 1.0);
}
)";

const char* kLineVS = R"(#version 450 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in float a_alpha;
uniform mat4 u_mvp;
out float v_alpha;
void main() {
  v_alpha = a_alpha;
  gl_Position = u_mvp * vec4(a_pos, 1.0);
}
)";

const char* kLineGS = R"(#version 450 core
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
in float v_alpha[];
uniform vec2 u_viewport;
uniform float u_extent;
noperspective out vec2 g_local;
flat out float g_len;
flat out vec2 g_alpha;
void corner(vec2 p, float z, vec2 local, float len, vec2 alpha) {
  gl_Position = vec4(p / u_viewport * 2.0 - 1.0, z, 1.0);
  g_local = local;
  g_len = len;
  g_alpha = alpha;
  EmitVertex();
}
void main() {
  vec4 c0 = gl_in[0].gl_Position, c1 = gl_in[1].gl_Position;
  float a0 = v_alpha[0], a1 = v_alpha[1];
  float s0 = c0.z + c0.w, s1 = c1.z + c1.w;
  if (s0 < 0.0 && s1 < 0.0) return;
  if (s0 < 0.0) {
    float t = s0 / (s0 - s1);
    c0 = mix(c0, c1, t);
    a0 = mix(a0, a1, t);
  } else if (s1 < 0.0) {
    float t = s1 / (s1 - s0);
    c1 = mix(c1, c0, t);
    a1 = mix(a1, a0, t);
  }
  vec3 n0 = c0.xyz / c0.w, n1 = c1.xyz / c1.w;
  vec2 p0 = (n0.xy * 0.5 + 0.5) * u_viewport, p1 = (n1.xy * 0.5 + 0.5) * u_viewport;
  vec2 d = p1 - p0;
  float len = length(d);
  vec2 dir = len > 1e-6 ? d / len : vec2(1.0, 0.0);
  vec2 nrm = vec2(-dir.y, dir.x);
  float e = u_extent;
  vec2 alpha = vec2(a0, a1);
  // Window depth is affine along the projected line: extrapolate it to the extruded ends, so that
  // a pixel gets the same depth from a segment and from any piece of it (the depth test does not
  // depend on where a line was clipped).
  float dz = len > 1e-6 ? (n1.z - n0.z) * e / len : 0.0;
  float z0 = clamp(n0.z - dz, -1.0, 1.0), z1 = clamp(n1.z + dz, -1.0, 1.0);  // end-on: no clipping
  corner(p0 - dir * e - nrm * e, z0, vec2(-e, -e), len, alpha);
  corner(p0 - dir * e + nrm * e, z0, vec2(-e, e), len, alpha);
  corner(p1 + dir * e - nrm * e, z1, vec2(len + e, -e), len, alpha);
  corner(p1 + dir * e + nrm * e, z1, vec2(len + e, e), len, alpha);
  EndPrimitive();
}
)";

const char* kLineFS = R"(#version 450 core
noperspective in vec2 g_local;
flat in float g_len;
flat in vec2 g_alpha;
uniform float u_half;
uniform vec4 u_mask0;
uniform vec4 u_mask1;
layout(location = 0) out vec4 o0;
layout(location = 1) out vec4 o1;
void main() {
  float along = g_local.x, across = g_local.y;
  float dist;
  if (along < 0.0) dist = length(vec2(along, across));
  else if (along > g_len) dist = length(vec2(along - g_len, across));
  else dist = abs(across);
  float cov = clamp(u_half + 0.5 - dist, 0.0, 1.0);
  float t = g_len > 0.0 ? clamp(along / g_len, 0.0, 1.0) : 0.5;
  float a = cov * clamp(mix(g_alpha.x, g_alpha.y, t), 0.0, 1.0);
  if (a <= 0.0) discard;
  o0 = u_mask0 * a;
  o1 = u_mask1 * a;
}
)";

GLuint compile(GLenum kind, const char* src) {
  const GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    GLsizei n = 0;
    glGetShaderInfoLog(s, sizeof log, &n, log);
    glDeleteShader(s);
    throw std::runtime_error("shader compilation failed: " +
                             std::string(log, static_cast<size_t>(n)));
  }
  return s;
}

GLuint link(std::initializer_list<GLuint> shaders) {
  const GLuint p = glCreateProgram();
  for (GLuint s : shaders) glAttachShader(p, s);
  glLinkProgram(p);
  for (GLuint s : shaders) {
    glDetachShader(p, s);
    glDeleteShader(s);
  }
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    GLsizei n = 0;
    glGetProgramInfoLog(p, sizeof log, &n, log);
    glDeleteProgram(p);
    throw std::runtime_error("shader link failed: " + std::string(log, static_cast<size_t>(n)));
  }
  return p;
}

void check_gl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR)
    throw std::runtime_error(std::string("OpenGL error 0x") + std::to_string(e) + " in " + where);
}

void to_float_matrix(const Eigen::Matrix4d& m, float out[16]) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out[4 * c + r] = static_cast<float>(m(r, c));  // column-major
}

//! The drawing resolution: the output W x H, N x N samples a pixel, drawn at SW x SH.
struct DrawSize {
  int N, W, H, SW, SH;
};

//! The preconditions of Renderer::draw (draw.h). The colour arrays matter only when there are
//! faces to draw.
DrawSize check_arguments(const Surface& mesh, const std::vector<Vec3>& normals,
                         const Camera& camera, const DrawOptions& opt, int max_framebuffer_size) {
  if (opt.supersample < 1) throw UsageError("supersample must be at least 1");
  if (!(opt.line_width > 0.0) || !std::isfinite(opt.line_width))
    throw UsageError("line width must be positive");
  if (!normals.empty() && normals.size() != mesh.positions.size())
    throw UsageError("draw: one normal per vertex expected");
  const int N = opt.supersample;
  const int W = camera.width, H = camera.height;
  const int maxs = max_framebuffer_size;
  if (W < 1 || H < 1 || static_cast<long long>(W) * N > maxs ||
      static_cast<long long>(H) * N > maxs)
    throw UsageError("image size x supersample must be between 1 and " + std::to_string(maxs) +
                     " pixels per side");
  const int SW = W * N, SH = H * N;
  // Readback holds ~44 bytes per drawn pixel: keep it below ~2 GB.
  if (static_cast<long long>(SW) * SH > 45'000'000LL)
    throw UsageError("image size x supersample too large (" + std::to_string(SW) + "x" +
                     std::to_string(SH) +
                     " drawn pixels, at most 45 million): lower the supersampling");
  if (!mesh.faces.empty()) {
    const bool per_face = !opt.face_colors.empty();
    if (per_face && opt.face_colors.size() != mesh.faces.size())
      throw UsageError("draw: one face colour per triangle is required");
    const bool per_vertex = !opt.vertex_colors.empty();
    if (per_vertex && opt.vertex_colors.size() != mesh.positions.size())
      throw UsageError("draw: one vertex colour per vertex is required");
    if (per_vertex && per_face)
      throw UsageError("draw: give face colours or vertex colours, not both");
  }
  return {N, W, H, SW, SH};
}

//! Camera-relative coordinates: positions are sent to the GPU relative to the camera's target,
//! so the floats stay precise far from the origin.
struct CameraFrame {
  Vec3 origin;    //!< the camera's target, subtracted from every position
  float mvp[16];  //!< projection x view of the shifted positions, column-major
  Vec3 eye;       //!< the eye, relative to `origin`
};

CameraFrame camera_frame(const Camera& camera) {
  CameraFrame cf;
  cf.origin = camera.target;
  Eigen::Matrix4d view = camera.view_matrix();
  view.block<3, 1>(0, 3) += view.block<3, 3>(0, 0) * cf.origin;
  to_float_matrix(camera.projection_matrix() * view, cf.mvp);
  cf.eye = camera.eye - cf.origin;
  return cf;
}

//! The mesh pass's vertex buffer (position relative to `origin`, normal: six floats a vertex;
//! zero normals when none are given) and index buffer.
struct MeshBuffers {
  std::vector<float> vertices;
  std::vector<GLuint> indices;
};

MeshBuffers mesh_buffers(const Surface& mesh, const std::vector<Vec3>& normals,
                         const Vec3& origin) {
  MeshBuffers mb;
  mb.vertices.resize(6 * mesh.positions.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3 p = mesh.positions[i] - origin;
    const Vec3 n = normals.empty() ? Vec3::Zero() : normals[i];
    for (int k = 0; k < 3; ++k) {
      mb.vertices[6 * i + k] = static_cast<float>(p[k]);
      mb.vertices[6 * i + 3 + k] = static_cast<float>(n[k]);
    }
  }
  mb.indices.reserve(3 * mesh.faces.size());
  for (const Face& f : mesh.faces)
    for (int v : f) mb.indices.push_back(static_cast<GLuint>(v));
  return mb;
}

//! The line pass's vertex buffer (position relative to `origin`, alpha clamped to [0, 1]: four
//! floats a segment end) and the range of each line type in it.
struct LineBuffer {
  std::vector<float> vertices;
  std::array<int, kLineTypeCount> first{}, count{};  //!< in vertices (two a segment)
};

//! \throw std::logic_error if the segments are not grouped by type in increasing type order.
LineBuffer line_buffer(const LineSet& lines, const Vec3& origin) {
  LineBuffer lb;
  lb.vertices.reserve(8 * lines.segments.size());
  int prev_type = -1;
  for (size_t i = 0; i < lines.segments.size(); ++i) {
    const Segment& s = lines.segments[i];
    const int t = static_cast<int>(s.type);
    if (t < prev_type) throw std::logic_error("draw: segments must be grouped by type");
    if (t != prev_type) lb.first[t] = static_cast<int>(2 * i);
    prev_type = t;
    lb.count[t] += 2;
    for (int e = 0; e < 2; ++e) {
      const Vec3 p = s.p[e] - origin;
      lb.vertices.push_back(static_cast<float>(p.x()));
      lb.vertices.push_back(static_cast<float>(p.y()));
      lb.vertices.push_back(static_cast<float>(p.z()));
      lb.vertices.push_back(static_cast<float>(std::clamp(s.alpha[e], 0.0, 1.0)));
    }
  }
  return lb;
}

//! The surface pass's fixed-function state: clear colour and depth, depth test, polygon offset
//! (so the lines drawn on the surface pass the depth test), back-face culling, no blending.
void set_surface_state(const DrawOptions& opt) {
  const GLenum bufs[1] = {GL_COLOR_ATTACHMENT0};
  glDrawBuffers(1, bufs);
  glClearColor(static_cast<float>(opt.background.r), static_cast<float>(opt.background.g),
               static_cast<float>(opt.background.b), 1.0f);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(static_cast<float>(opt.offset_factor), static_cast<float>(opt.offset_units));
  if (opt.cull_back_faces) {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
  } else {
    glDisable(GL_CULL_FACE);
  }
  glDisable(GL_BLEND);
}

//! The uniforms of the mesh program (in use): camera, shading and where the base colour comes
//! from (the surface colour, or the background when unshaded, unless face or vertex colours are
//! given).
void set_mesh_uniforms(GLuint prog, const CameraFrame& cf, const DrawOptions& opt) {
  glUniformMatrix4fv(glGetUniformLocation(prog, "u_mvp"), 1, GL_FALSE, cf.mvp);
  glUniform3f(glGetUniformLocation(prog, "u_eye"), static_cast<float>(cf.eye.x()),
              static_cast<float>(cf.eye.y()), static_cast<float>(cf.eye.z()));
  glUniform1i(glGetUniformLocation(prog, "u_shading"), static_cast<int>(opt.shading));
  const Rgb sc = opt.shading == Shading::none ? opt.background : opt.surface;
  glUniform3f(glGetUniformLocation(prog, "u_color"), static_cast<float>(sc.r),
              static_cast<float>(sc.g), static_cast<float>(sc.b));
  glUniform1i(glGetUniformLocation(prog, "u_face_colors"), opt.face_colors.empty() ? 0 : 1);
  glUniform1i(glGetUniformLocation(prog, "u_vertex_colors"), opt.vertex_colors.empty() ? 0 : 1);
  glUniform1i(glGetUniformLocation(prog, "u_flat"), opt.flat_shading ? 1 : 0);
}

//! A new shader storage buffer, bound at binding 0, with the face colours as RGBA floats (one
//! zero entry when there are none: the binding must exist either way). The caller deletes it.
GLuint upload_face_colors(const DrawOptions& opt) {
  const bool per_face = !opt.face_colors.empty();
  std::vector<float> fc(per_face ? 4 * opt.face_colors.size() : 4, 0.0f);
  for (size_t i = 0; per_face && i < opt.face_colors.size(); ++i) {
    fc[4 * i] = static_cast<float>(opt.face_colors[i].r);
    fc[4 * i + 1] = static_cast<float>(opt.face_colors[i].g);
    fc[4 * i + 2] = static_cast<float>(opt.face_colors[i].b);
    fc[4 * i + 3] = 1.0f;
  }
  GLuint ssbo = 0;
  glGenBuffers(1, &ssbo);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, ssbo);
  glBufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(fc.size() * sizeof(float)),
               fc.data(), GL_STREAM_DRAW);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, ssbo);
  return ssbo;
}

//! The vertex colours as RGB floats into `vbo`, as vertex attribute 2 (enabled).
void upload_vertex_colors(GLuint vbo, const std::vector<Rgb>& colors) {
  std::vector<float> vc(3 * colors.size());
  for (size_t i = 0; i < colors.size(); ++i) {
    vc[3 * i] = static_cast<float>(colors[i].r);
    vc[3 * i + 1] = static_cast<float>(colors[i].g);
    vc[3 * i + 2] = static_cast<float>(colors[i].b);
  }
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vc.size() * sizeof(float)), vc.data(),
               GL_STREAM_DRAW);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
}

//! What the two passes leave in the framebuffer, read back (bottom-up rows, SW x SH).
struct Readback {
  std::vector<std::uint8_t> color;  //!< RGBA8 of the surface pass
  std::vector<float> lines0;        //!< RGBA coverage of line types 0-3
  std::vector<float> lines1;        //!< RGBA coverage of line types 4-5 (and two unused channels)
  std::vector<float> depth;         //!< window depth of the surface pass
};

//! The readback's depth into res.depth at drawing resolution, rows flipped to top-down.
void store_depth(const std::vector<float>& depth_up, int SW, int SH, DrawResult& res) {
  res.depth.resize(static_cast<size_t>(SW) * SH);
  res.depth_width = SW;
  res.depth_height = SH;
  for (int y = 0; y < SH; ++y)
    std::copy(depth_up.begin() + static_cast<std::ptrdiff_t>(y) * SW,
              depth_up.begin() + static_cast<std::ptrdiff_t>(y + 1) * SW,
              res.depth.begin() + static_cast<std::ptrdiff_t>(SH - 1 - y) * SW);
}

//! Box-filters the readback down to W x H, flips it to top-down and composites the image:
//! background or shading, then the line types over it in the order boundaries, ridges, valleys,
//! apparent ridges, suggestive contours, contours (contours on top). Fills res.image and the
//! per-type coverage, ink and pixel counts.
void compose(const Readback& rb, const DrawSize& sz, const DrawOptions& opt, DrawResult& res) {
  const int N = sz.N, W = sz.W, H = sz.H, SW = sz.SW, SH = sz.SH;
  for (auto& c : res.coverage) c.assign(static_cast<size_t>(W) * H, 0.0f);
  res.image = Image(W, H);
  const double inv = 1.0 / (static_cast<double>(N) * N);
  constexpr LineType kOrder[kLineTypeCount] = {LineType::boundary,   LineType::ridge,
                                               LineType::valley,     LineType::apparent,
                                               LineType::suggestive, LineType::contour};
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      double rgb[3] = {0, 0, 0};
      double cov[kLineTypeCount] = {0, 0, 0, 0, 0, 0};
      for (int sy = 0; sy < N; ++sy) {
        const int gy = SH - 1 - (y * N + sy);  // GL row of this sub-row
        for (int sx = 0; sx < N; ++sx) {
          const size_t gi = static_cast<size_t>(gy) * SW + static_cast<size_t>(x * N + sx);
          for (int k = 0; k < 3; ++k) rgb[k] += rb.color[4 * gi + k];
          for (int k = 0; k < 4; ++k) cov[k] += rb.lines0[4 * gi + k];
          for (int k = 0; k < 2; ++k) cov[4 + k] += rb.lines1[4 * gi + k];
        }
      }
      const size_t oi = static_cast<size_t>(y) * W + x;
      double out[3];
      for (int k = 0; k < 3; ++k) out[k] = rgb[k] * inv / 255.0;
      for (int t = 0; t < kLineTypeCount; ++t) {
        const double c = std::clamp(cov[t] * inv, 0.0, 1.0);
        cov[t] = c;
        res.coverage[t][oi] = static_cast<float>(c);
        res.ink[t] += c;
        if (c > kPixelCoverageThreshold) ++res.pixels[t];
      }
      for (LineType lt : kOrder) {
        const double c = cov[static_cast<int>(lt)];
        if (c <= 0.0) continue;
        const Rgb col = opt.colored ? line_color(lt) : opt.ink;
        out[0] = out[0] * (1.0 - c) + col.r * c;
        out[1] = out[1] * (1.0 - c) + col.g * c;
        out[2] = out[2] * (1.0 - c) + col.b * c;
      }
      std::uint8_t* p = res.image.pixel(x, y);
      p[0] = to_byte(out[0]);
      p[1] = to_byte(out[1]);
      p[2] = to_byte(out[2]);
      p[3] = 255;
    }
  }
}

}  // namespace

struct Renderer::Impl {
  GLContext context;
  GLuint mesh_prog = 0, line_prog = 0;
  GLuint vao = 0, mesh_vbo = 0, mesh_ebo = 0, line_vbo = 0, color_vbo = 0;
  GLuint fbo = 0, rb_color = 0, rb_lines0 = 0, rb_lines1 = 0, rb_depth = 0;
  int fb_w = 0, fb_h = 0;

  Impl() {
    mesh_prog = link({compile(GL_VERTEX_SHADER, kMeshVS), compile(GL_FRAGMENT_SHADER, kMeshFS)});
    line_prog = link({compile(GL_VERTEX_SHADER, kLineVS), compile(GL_GEOMETRY_SHADER, kLineGS),
                      compile(GL_FRAGMENT_SHADER, kLineFS)});
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &mesh_vbo);
    glGenBuffers(1, &mesh_ebo);
    glGenBuffers(1, &line_vbo);
    glGenBuffers(1, &color_vbo);
    check_gl("renderer setup");
  }
  ~Impl() {
    release_framebuffer();
    glDeleteBuffers(1, &mesh_vbo);
    glDeleteBuffers(1, &mesh_ebo);
    glDeleteBuffers(1, &line_vbo);
    glDeleteBuffers(1, &color_vbo);
    glDeleteVertexArrays(1, &vao);
    glDeleteProgram(mesh_prog);
    glDeleteProgram(line_prog);
  }
  void release_framebuffer() {
    if (fbo) glDeleteFramebuffers(1, &fbo);
    const GLuint rbs[4] = {rb_color, rb_lines0, rb_lines1, rb_depth};
    for (GLuint r : rbs)
      if (r) glDeleteRenderbuffers(1, &r);
    fbo = rb_color = rb_lines0 = rb_lines1 = rb_depth = 0;
    fb_w = fb_h = 0;
  }
  void ensure_framebuffer(int w, int h) {
    if (fbo && fb_w == w && fb_h == h) return;
    release_framebuffer();
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    const auto make = [&](GLuint& rb, GLenum format, GLenum attachment) {
      glGenRenderbuffers(1, &rb);
      glBindRenderbuffer(GL_RENDERBUFFER, rb);
      glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, rb);
    };
    make(rb_color, GL_RGBA8, GL_COLOR_ATTACHMENT0);
    make(rb_lines0, GL_RGBA16F, GL_COLOR_ATTACHMENT1);
    make(rb_lines1, GL_RGBA16F, GL_COLOR_ATTACHMENT2);
    make(rb_depth, GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      release_framebuffer();
      throw std::runtime_error("framebuffer incomplete (status 0x" + std::to_string(status) + ")");
    }
    fb_w = w;
    fb_h = h;
    check_gl("framebuffer setup");
  }
  //! Pass 1: the surface into colour attachment 0 and the depth buffer.
  void surface_pass(const MeshBuffers& mb, const CameraFrame& cf, const DrawOptions& opt) {
    set_surface_state(opt);
    if (!mb.indices.empty()) {
      glUseProgram(mesh_prog);
      set_mesh_uniforms(mesh_prog, cf, opt);
      const GLuint face_color_buffer = upload_face_colors(opt);
      glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mb.vertices.size() * sizeof(float)),
                   mb.vertices.data(), GL_STREAM_DRAW);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh_ebo);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                   static_cast<GLsizeiptr>(mb.indices.size() * sizeof(GLuint)), mb.indices.data(),
                   GL_STREAM_DRAW);
      glEnableVertexAttribArray(0);
      glEnableVertexAttribArray(1);
      glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
      glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                            reinterpret_cast<const void*>(3 * sizeof(float)));
      const bool per_vertex = !opt.vertex_colors.empty();
      if (per_vertex) upload_vertex_colors(color_vbo, opt.vertex_colors);
      glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(mb.indices.size()), GL_UNSIGNED_INT,
                     nullptr);
      if (per_vertex) glDisableVertexAttribArray(2);
      glDisableVertexAttribArray(1);
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, 0);
      glDeleteBuffers(1, &face_color_buffer);
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_CULL_FACE);
    check_gl("surface pass");
  }

  //! Pass 2: the lines into colour attachments 1 and 2, one channel per type, MAX blending (the
  //! coverage of overlapping segments does not add up, and the result does not depend on the
  //! drawing order), depth test against the surface without depth writes.
  void line_pass(const LineSet& lines, const CameraFrame& cf, const DrawOptions& opt,
                 const DrawSize& sz) {
    const GLenum bufs[2] = {GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
    glDrawBuffers(2, bufs);
    const float zero[4] = {0, 0, 0, 0};
    glClearBufferfv(GL_COLOR, 0, zero);
    glClearBufferfv(GL_COLOR, 1, zero);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendEquation(GL_MAX);
    glBlendFunc(GL_ONE, GL_ONE);
    const LineBuffer lb = line_buffer(lines, cf.origin);
    if (!lb.vertices.empty()) {
      glUseProgram(line_prog);
      glUniformMatrix4fv(glGetUniformLocation(line_prog, "u_mvp"), 1, GL_FALSE, cf.mvp);
      glUniform2f(glGetUniformLocation(line_prog, "u_viewport"), static_cast<float>(sz.SW),
                  static_cast<float>(sz.SH));
      const double half = 0.5 * opt.line_width * sz.N;
      glUniform1f(glGetUniformLocation(line_prog, "u_half"), static_cast<float>(half));
      glUniform1f(glGetUniformLocation(line_prog, "u_extent"), static_cast<float>(half + 1.0));
      glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lb.vertices.size() * sizeof(float)),
                   lb.vertices.data(), GL_STREAM_DRAW);
      glEnableVertexAttribArray(0);
      glEnableVertexAttribArray(1);
      glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
      glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 4 * sizeof(float),
                            reinterpret_cast<const void*>(3 * sizeof(float)));
      const GLint m0 = glGetUniformLocation(line_prog, "u_mask0");
      const GLint m1 = glGetUniformLocation(line_prog, "u_mask1");
      for (int t = 0; t < kLineTypeCount; ++t) {
        if (!lb.count[t]) continue;
        float mask[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // the type's channel in the two targets
        mask[t] = 1.0f;
        glUniform4fv(m0, 1, mask);
        glUniform4fv(m1, 1, mask + 4);
        glDrawArrays(GL_LINES, lb.first[t], lb.count[t]);
      }
      glDisableVertexAttribArray(1);
    }
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    check_gl("line pass");
  }

  //! The three colour attachments and the depth buffer, bottom-up rows; unbinds the framebuffer.
  Readback read_back(int SW, int SH) {
    Readback rb;
    const size_t n = static_cast<size_t>(SW) * SH;
    rb.color.resize(4 * n);
    rb.lines0.resize(4 * n);
    rb.lines1.resize(4 * n);
    rb.depth.resize(n);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, SW, SH, GL_RGBA, GL_UNSIGNED_BYTE, rb.color.data());
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, SW, SH, GL_RGBA, GL_FLOAT, rb.lines0.data());
    glReadBuffer(GL_COLOR_ATTACHMENT2);
    glReadPixels(0, 0, SW, SH, GL_RGBA, GL_FLOAT, rb.lines1.data());
    glReadPixels(0, 0, SW, SH, GL_DEPTH_COMPONENT, GL_FLOAT, rb.depth.data());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    check_gl("readback");
    return rb;
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;
const GLContext& Renderer::context() const { return impl_->context; }

// Setup, the two GPU passes, readback, then the CPU side: depth, downsampling and compositing.
DrawResult Renderer::draw(const Surface& mesh, const std::vector<Vec3>& normals,
                          const LineSet& lines, const Camera& camera, const DrawOptions& opt) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  Impl& g = *impl_;
  const DrawSize sz = check_arguments(mesh, normals, camera, opt, g.context.max_framebuffer_size());
  g.ensure_framebuffer(sz.SW, sz.SH);
  const CameraFrame cf = camera_frame(camera);
  const MeshBuffers mb = mesh_buffers(mesh, normals, cf.origin);

  glBindFramebuffer(GL_FRAMEBUFFER, g.fbo);
  glViewport(0, 0, sz.SW, sz.SH);
  glBindVertexArray(g.vao);
  g.surface_pass(mb, cf, opt);
  g.line_pass(lines, cf, opt, sz);
  const Readback rb = g.read_back(sz.SW, sz.SH);
  const auto t1 = clock::now();

  DrawResult res;
  store_depth(rb.depth, sz.SW, sz.SH, res);
  compose(rb, sz, opt, res);
  const auto t2 = clock::now();
  res.draw_seconds = std::chrono::duration<double>(t1 - t0).count();
  res.compose_seconds = std::chrono::duration<double>(t2 - t1).count();
  return res;
}

}  // namespace curv::render
