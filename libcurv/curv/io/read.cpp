// The validating front door: file loading, format dispatch, the checks common to all formats and
// the report. The format parsers live in read_off.cpp, read_obj.cpp, read_ply.cpp, read_stl.cpp
// and read_xyz.cpp; their shared helpers in detail_read.h / read_common.cpp.
#include "curv/io/read.h"

#include "curv/core/error.h"
#include "curv/core/topology.h"
#include "curv/io/detail_read.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <new>
#include <numeric>
#include <stdexcept>

namespace curv {

namespace {

using io_detail::Context;
using io_detail::Parsed;

// MemAvailable from /proc/meminfo in bytes, or the largest size_t when unknown.
std::size_t available_memory() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  unsigned long long kb = 0;
  std::string unit;
  while (in >> key >> kb) {
    std::getline(in, unit);
    if (key == "MemAvailable:") return static_cast<std::size_t>(kb) * 1024;
  }
  return SIZE_MAX;
}

std::string lower_extension(const std::string& name) {
  const std::size_t slash = name.find_last_of('/');
  const std::size_t dot = name.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = name.substr(dot);
  for (char& c : ext)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return ext;
}

// Vertices whose exact position repeats an earlier vertex (-0 and +0 are the same position).
int count_duplicate_positions(const std::vector<Vec3>& p) {
  std::vector<int> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](int a, int b) {
    const Vec3 &u = p[a], &v = p[b];
    if (u.x() != v.x()) return u.x() < v.x();
    if (u.y() != v.y()) return u.y() < v.y();
    return u.z() < v.z();
  };
  std::sort(order.begin(), order.end(), less);
  int dup = 0;
  for (std::size_t i = 1; i < order.size(); ++i)
    if (p[order[i]] == p[order[i - 1]]) ++dup;
  return dup;
}

Surface read_checked(const std::string& name, std::string_view bytes, const ReadOptions& options,
                     ReadReport* report) {
  if (options.require_mesh && options.require_point_cloud)
    throw UsageError("read_surface: require_mesh and require_point_cloud exclude each other");
  Context ctx;
  ctx.name = name;
  ctx.data = bytes;
  ctx.memory_limit = options.memory_limit != 0 ? options.memory_limit : available_memory();

  const std::string ext = lower_extension(name);
  void (*parse)(const Context&, Parsed&) = nullptr;
  if (ext == ".off") parse = io_detail::parse_off;
  else if (ext == ".obj") parse = io_detail::parse_obj;
  else if (ext == ".ply") parse = io_detail::parse_ply;
  else if (ext == ".stl") parse = io_detail::parse_stl;
  else if (ext == ".xyz") parse = io_detail::parse_xyz;
  else if (ext.empty()) ctx.fail("no file extension (expected .off, .obj, .ply, .stl or .xyz)");
  else
    ctx.fail("unknown file extension " + io_detail::quote(ext) +
             " (expected .off, .obj, .ply, .stl or .xyz)");
  if (bytes.empty()) ctx.fail("empty file");

  Parsed parsed;
  parse(ctx, parsed);
  Surface& s = parsed.surface;
  if (s.positions.empty()) ctx.fail("no vertices");
  if (s.is_mesh() && s.faces.empty()) ctx.fail("no faces");
  if (options.require_mesh && !s.is_mesh())
    ctx.fail("a point cloud (no faces), but a mesh is required");
  if (options.require_point_cloud && s.is_mesh())
    ctx.fail("a mesh, but a point cloud is required");
  s.source = name;

  if (report != nullptr) {
    ReadReport r;
    r.format = parsed.format;
    r.polygons = parsed.polygons;
    r.triangulated_polygons = parsed.triangulated_polygons;
    r.normals_read = s.has_normals();
    r.duplicate_positions = count_duplicate_positions(s.positions);
    if (s.is_mesh()) {
      const MeshTopology topo(s);
      r.unreferenced_vertices = topo.num_unreferenced_vertices();
      r.degenerate_faces = topo.num_degenerate_faces();
      r.nonmanifold_edges = topo.num_nonmanifold_edges();
      r.nonmanifold_vertices = topo.num_nonmanifold_vertices();
      r.boundary_edges = topo.num_boundary_edges();
    }
    *report = std::move(r);
  }
  return std::move(s);
}

Surface read_guarded(const std::string& name, std::string_view bytes, const ReadOptions& options,
                     ReadReport* report) {
  try {
    return read_checked(name, bytes, options, report);
  } catch (const std::bad_alloc&) {
    throw InputError(name + ": out of memory while reading");
  } catch (const std::length_error&) {
    throw InputError(name + ": out of memory while reading (array too large)");
  }
}

// The whole file in memory. Non-regular files (pipes, devices) are read up to the memory limit
// only, so an endless stream cannot exhaust the machine.
std::string load_file(const std::string& path, std::size_t limit) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path + ": cannot open (" + std::strerror(errno) + ")");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(path + ": cannot stat (" + std::strerror(errno) + ")");
  if (S_ISDIR(st.st_mode)) throw InputError(path + ": is a directory");
  std::string data;
  try {
    if (S_ISREG(st.st_mode)) data.reserve(static_cast<std::size_t>(st.st_size));
    char chunk[1 << 16];
    for (;;) {
      const ssize_t got = ::read(fd, chunk, sizeof chunk);
      if (got < 0) {
        if (errno == EINTR) continue;
        throw InputError(path + ": read error (" + std::strerror(errno) + ")");
      }
      if (got == 0) break;
      if (!S_ISREG(st.st_mode) && data.size() + static_cast<std::size_t>(got) > limit)
        throw InputError(path + ": file larger than the memory limit of " + std::to_string(limit) +
                         " bytes");
      data.append(chunk, static_cast<std::size_t>(got));
    }
  } catch (const std::bad_alloc&) {
    throw InputError(path + ": out of memory while loading the file");
  }
  return data;
}

}  // namespace

Surface read_surface(const std::string& path, const ReadOptions& options, ReadReport* report) {
  const std::size_t limit = options.memory_limit != 0 ? options.memory_limit : available_memory();
  // Refuse unknown extensions before reading anything.
  const std::string ext = lower_extension(path);
  if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl" && ext != ".xyz")
    return read_guarded(path, {}, options, report);  // throws the extension error
  const std::string data = load_file(path, limit);
  return read_guarded(path, data, options, report);
}

Surface read_surface_from_memory(const std::string& name, const std::string& bytes,
                                 const ReadOptions& options, ReadReport* report) {
  return read_guarded(name, bytes, options, report);
}

}  // namespace curv
