#pragma once
//! \file The checks of the mesh and point-cloud readers (curv::read_surface_from_memory) for the
//! fuzz targets off, obj, ply_*, stl_* and xyz. See harness_common.h.
#include "harness_common.h"

#include "curv/core/error.h"
#include "curv/io/read.h"

#include <cstddef>
#include <exception>
#include <string>
#include <vector>

namespace curv::fuzz {

//! The memory budget the targets read with: a declared count beyond it must be refused before
//! anything is allocated (libFuzzer's -rss_limit_mb / -malloc_limit_mb catch a reader that does
//! not).
inline constexpr std::size_t kFuzzMemoryLimit = std::size_t{1} << 28;

//! The guarantees of a successful read (read.h): at least one vertex; a mesh has faces and a
//! point cloud none; every index in range; finite positions and normals, one normal per vertex if
//! any; face_source maps the fan triangles, in order, onto the input polygons 0..n-1 (a PLY strip
//! triangle is one input face); the report agrees with the surface (recounted here where cheap);
//! an STL is welded (no repeated position).
inline std::string check_surface(const std::string& name, const Surface& s, const ReadReport& r) {
  const std::size_t nv = s.positions.size(), nf = s.faces.size();
  if (nv == 0) return "no vertices";
  if (s.is_mesh() == s.faces.empty()) return "mesh without faces or point cloud with faces";
  if (s.face_source.size() != nf) return "face_source size differs from the face count";
  if (!s.normals.empty() && s.normals.size() != nv) return "normal count differs from vertex count";
  if (s.source != name) return "source is not the name given";
  if (r.normals_read != s.has_normals()) return "report.normals_read disagrees";
  for (const Vec3& p : s.positions)
    if (!p.allFinite()) return "non-finite position";
  for (const Vec3& n : s.normals)
    if (!n.allFinite()) return "non-finite normal";
  std::vector<unsigned char> used(nv, 0);
  int degenerate = 0;
  for (const Face& f : s.faces) {
    for (int k : f) {
      if (k < 0 || static_cast<std::size_t>(k) >= nv) return "face index out of range";
      used[static_cast<std::size_t>(k)] = 1;
    }
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) ++degenerate;
  }
  if (s.is_mesh()) {
    if (s.input_face_count <= 0) return "mesh with input_face_count <= 0";
    if (s.face_source.front() != 0) return "face_source does not start at polygon 0";
    for (std::size_t t = 1; t < nf; ++t) {
      const int step = s.face_source[t] - s.face_source[t - 1];
      if (step != 0 && step != 1) return "face_source skips or reorders polygons";
    }
    if (s.face_source.back() != s.input_face_count - 1)
      return "face_source does not end at the last polygon";
    int unreferenced = 0;
    for (unsigned char u : used) unreferenced += u == 0;
    if (r.unreferenced_vertices != unreferenced) return "report.unreferenced_vertices is wrong";
    if (r.degenerate_faces != degenerate) return "report.degenerate_faces is wrong";
    const long long edge_bound = 3 * static_cast<long long>(nf);
    if (r.boundary_edges < 0 || r.boundary_edges > edge_bound)
      return "report.boundary_edges out of range";
    if (r.nonmanifold_edges < 0 || r.nonmanifold_edges > edge_bound)
      return "report.nonmanifold_edges out of range";
    if (r.nonmanifold_vertices < 0 || static_cast<std::size_t>(r.nonmanifold_vertices) > nv)
      return "report.nonmanifold_vertices out of range";
  } else {
    if (s.input_face_count != 0) return "point cloud with input_face_count != 0";
    if (r.unreferenced_vertices != 0 || r.degenerate_faces != 0 || r.boundary_edges != 0)
      return "point cloud with mesh counts in the report";
  }
  if (r.polygons != s.input_face_count) return "report.polygons differs from input_face_count";
  if (r.triangulated_polygons < 0 || r.triangulated_polygons > r.polygons)
    return "report.triangulated_polygons out of range";
  if (r.strip_triangles < 0 || r.strip_triangles > r.polygons - r.triangulated_polygons)
    return "report.strip_triangles out of range";
  if (r.strip_glue < 0) return "report.strip_glue is negative";
  if ((r.triangulated_polygons == 0) != (nf == static_cast<std::size_t>(r.polygons)))
    return "report.triangulated_polygons disagrees with the triangle count";
  if (r.duplicate_positions < 0 || static_cast<std::size_t>(r.duplicate_positions) >= nv)
    return "report.duplicate_positions out of range";
  const std::string ext = name.substr(name.rfind('.') + 1);
  if (r.format.rfind(ext == "ply" ? "ply-" : ext == "stl" ? "stl-" : ext, 0) != 0)
    return "report.format '" + r.format + "' does not match the extension";
  if (ext == "stl" && r.duplicate_positions != 0) return "STL not welded: repeated positions";
  return "";
}

//! Reads `bytes` as the file `name` and checks the outcome: a surface keeping check_surface's
//! guarantees, or an InputError whose message keeps check_message's. Anything else (another
//! exception) is a broken guarantee. Crashes and sanitizer reports are the fuzzer's to catch.
inline std::string check_surface_input(const std::string& name, const std::string& bytes) {
  ReadOptions options;
  options.memory_limit = kFuzzMemoryLimit;
  try {
    ReadReport report;
    const Surface s = read_surface_from_memory(name, bytes, options, &report);
    const std::string broken = check_surface(name, s, report);
    if (!broken.empty()) return broken;
    // The report must not change what is read.
    const Surface again = read_surface_from_memory(name, bytes, options);
    if (again.positions != s.positions || again.faces != s.faces || again.normals != s.normals ||
        again.face_source != s.face_source)
      return "reading with and without a report gave different surfaces";
    return "";
  } catch (const InputError& e) {
    return check_message(e.what(), name, /*printable=*/true);
  } catch (const std::exception& e) {
    return std::string("unexpected exception (not InputError): ") + e.what();
  } catch (...) {
    return "unexpected non-standard exception";
  }
}

}  // namespace curv::fuzz
