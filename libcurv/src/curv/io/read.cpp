// The validating front door: file loading, format dispatch, the checks common to all formats and
// the report. The format parsers live in read_off.cpp, read_obj.cpp, read_ply.cpp, read_stl.cpp
// and read_xyz.cpp; their shared helpers in parse.h / parse.cpp.
#include "curv/io/read.h"

#include "curv/core/error.h"
#include "curv/core/orientation.h"
#include "curv/core/parallel.h"
#include "curv/core/topology.h"
#include "curv/core/topology_access.h"
#include "curv/io/parse.h"
#include "curv/normals/cloud_orientation.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <new>
#include <numeric>
#include <stdexcept>

namespace curv {

namespace {

using detail::Context;
using detail::Parsed;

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

// Vertices whose exact position repeats an earlier vertex (-0 and +0 are the same position): the
// number of positions equal to their predecessor in sorted order. A sorted copy of the positions,
// not of their indices: the indirect comparisons' cache misses cost more than the copy. Large
// inputs are sorted in two halves on two threads and merged; any sort gives the same count (the
// order's equivalence classes are those of ==, and their order is the same).
int count_duplicate_positions(const std::vector<Vec3>& p, int threads) {
  std::vector<std::array<double, 3>> sorted(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) sorted[i] = {p[i].x(), p[i].y(), p[i].z()};
  auto less = [](const std::array<double, 3>& u, const std::array<double, 3>& v) {
    if (u[0] != v[0]) return u[0] < v[0];
    if (u[1] != v[1]) return u[1] < v[1];
    return u[2] < v[2];
  };
  if (resolve_threads(threads) >= 2 && sorted.size() >= (std::size_t{1} << 16)) {
    const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
    parallel_for(2, 2, 1, [&](int begin, int) {
      if (begin == 0)
        std::sort(sorted.begin(), mid, less);
      else
        std::sort(mid, sorted.end(), less);
    });
    std::inplace_merge(sorted.begin(), mid, sorted.end(), less);
  } else {
    std::sort(sorted.begin(), sorted.end(), less);
  }
  int dup = 0;
  for (std::size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i][0] == sorted[i - 1][0] && sorted[i][1] == sorted[i - 1][1] &&
        sorted[i][2] == sorted[i - 1][2])
      ++dup;
  return dup;
}

// Parses and checks `bytes`; the report is made by make_report, after the caller may have
// released the bytes (so the topology of a large mesh can reuse the file's memory).
Surface read_checked(const std::string& name, std::string_view bytes, const ReadOptions& options,
                     Parsed& parsed) {
  if (options.require_mesh && options.require_point_cloud)
    throw UsageError("read_surface: require_mesh and require_point_cloud exclude each other");
  Context ctx;
  ctx.name = name;
  ctx.data = bytes;
  ctx.memory_limit = options.memory_limit != 0 ? options.memory_limit : available_memory();
  ctx.threads = options.threads;

  const std::string ext = lower_extension(name);
  void (*parse)(const Context&, Parsed&) = nullptr;
  if (ext == ".off")
    parse = detail::parse_off;
  else if (ext == ".obj")
    parse = detail::parse_obj;
  else if (ext == ".ply")
    parse = detail::parse_ply;
  else if (ext == ".stl")
    parse = detail::parse_stl;
  else if (ext == ".xyz")
    parse = detail::parse_xyz;
  else if (ext.empty())
    ctx.fail("no file extension (expected .off, .obj, .ply, .stl or .xyz)");
  else
    ctx.fail("unknown file extension " + detail::quote(ext) +
             " (expected .off, .obj, .ply, .stl or .xyz)");
  if (bytes.empty()) ctx.fail("empty file");

  parse(ctx, parsed);
  Surface& s = parsed.surface;
  if (s.positions.empty()) ctx.fail("no vertices");
  if (s.is_mesh() && s.faces.empty()) ctx.fail("no faces");
  if (options.require_mesh && !s.is_mesh())
    ctx.fail("a point cloud (no faces), but a mesh is required");
  if (options.require_point_cloud && s.is_mesh()) ctx.fail("a mesh, but a point cloud is required");
  s.source = name;
  return std::move(s);
}

void make_report(const Parsed& parsed, const Surface& s, const ReadOptions& options,
                 const detail::OrientationResult& orientation,
                 const detail::CloudOrientationResult& cloud_orientation,
                 std::shared_ptr<const MeshTopology> topology, ReadReport* report) {
  if (report != nullptr) {
    ReadReport r;
    r.format = parsed.format;
    r.polygons = parsed.polygons;
    r.triangulated_polygons = parsed.triangulated_polygons;
    r.strip_triangles = parsed.strip_triangles;
    r.strip_glue = parsed.strip_glue;
    r.normals_read = s.has_normals();
    r.inconsistent_edges = orientation.inconsistent_edges;
    r.flipped_faces = orientation.flipped_faces;
    r.nonorientable_components = orientation.nonorientable;
    r.inconsistent_normals = cloud_orientation.disagreeing;
    r.flipped_normals = cloud_orientation.flipped;
    r.duplicate_positions = count_duplicate_positions(s.positions, options.threads);
    if (s.is_mesh()) {
      // The counts through a transient copy of the edges: the topology kept holds no edge
      // structures until they are used (never, for `rusinkiewicz`), so the estimate reuses their
      // memory.
      auto topo = topology ? std::move(topology) : std::make_shared<const MeshTopology>(s);
      detail::TopologyAccess::make_flags(*topo, s.faces);
      r.unreferenced_vertices = topo->num_unreferenced_vertices();
      r.degenerate_faces = topo->num_degenerate_faces();
      r.nonmanifold_edges = topo->num_nonmanifold_edges();
      r.nonmanifold_vertices = topo->num_nonmanifold_vertices();
      r.boundary_edges = topo->num_boundary_edges();
      if (options.keep_topology) r.topology = std::move(topo);
    }
    *report = std::move(r);
  }
}

// Reads the surface from `bytes`, calls `release()` (which may free them), then makes the report.
template <class Release>
Surface read_guarded(const std::string& name, std::string_view bytes, const ReadOptions& options,
                     ReadReport* report, Release release) {
  try {
    Parsed parsed;
    Surface s = read_checked(name, bytes, options, parsed);
    release();
    detail::OrientationResult orientation;
    detail::CloudOrientationResult cloud_orientation;
    std::shared_ptr<const MeshTopology> topology;
    if (s.is_mesh()) {
      topology = std::make_shared<const MeshTopology>(s);
      orientation = detail::orient_faces(s, *topology, options.orient);
      if (orientation.flipped_faces > 0) topology.reset();  // its corner order changed
    } else {
      cloud_orientation = detail::orient_cloud_normals(s, options.orient);
    }
    make_report(parsed, s, options, orientation, cloud_orientation, std::move(topology), report);
    return s;
  } catch (const std::bad_alloc&) {
    throw InputError(name + ": out of memory while reading");
  } catch (const std::length_error&) {
    throw InputError(name + ": out of memory while reading (array too large)");
  }
}

// The whole file in memory, read straight into one buffer of the file's size (no copies through
// a chunk, no growth: for a 100 MB mesh those cost more than parsing it). Non-regular files
// (pipes, devices) are read up to the memory limit only, so an endless stream cannot exhaust the
// machine.
//
// The file is read, not mapped: a mapping would spare the buffer's fresh pages, but a file that
// another process truncates while it is parsed would then end the process with SIGBUS instead
// of an error, and on the 1M torus a mapping measured no faster (1.09 s against 1.06 s wall for
// the whole `curv estimate -m rusinkiewicz`, 10 pairs).
struct FileBytes {
  std::unique_ptr<char[]> data;
  std::size_t size = 0;
  std::string_view view() const { return {data.get(), size}; }
};

// What a stream (no size to check against the memory limit) must show in its first bytes before
// more is read: a PLY its magic and, within kStreamHead bytes, its end_header; a text format no
// NUL byte; a binary STL its declared size, beyond which nothing is read. So /dev/zero or a
// runaway pipe is refused at once instead of being read up to the memory limit.
constexpr std::size_t kStreamHead = std::size_t{1} << 20;

//! Checks the head of a stream (`complete`: the stream ended within it); returns the number of
//! bytes the stream may hold at most (0: no bound but the memory limit). \throw InputError.
std::size_t check_stream_head(const std::string& path, const std::string& ext,
                              std::string_view head, bool complete, std::size_t limit) {
  const std::string_view h = head.substr(0, kStreamHead);
  const bool full = complete || h.size() == kStreamHead;
  const bool ascii_stl = ext == ".stl" && h.substr(0, 5) == "solid";
  if (ext == ".ply") {
    if (h.size() >= 3 && h.substr(0, 3) != "ply")
      throw InputError(path + ": not a PLY file (it does not start with 'ply')");
    if (full && h.find("end_header") == std::string_view::npos)
      throw InputError(path + ": no end_header in the first " + std::to_string(kStreamHead) +
                       " bytes of the stream");
  } else if (ext == ".off" || ext == ".obj" || ext == ".xyz" || ascii_stl) {
    if (h.find('\0') != std::string_view::npos)
      throw InputError(path + ": a NUL byte in the first " + std::to_string(h.size()) +
                       " bytes of a text format");
  } else if (ext == ".stl" && h.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, h.data() + 80, 4);  // little-endian, as the format is
    const std::uintmax_t bytes = 84 + 50 * static_cast<std::uintmax_t>(n);
    if (bytes > limit)
      throw InputError(path + ": declares " + std::to_string(n) +
                       " triangles, more than the memory limit allows");
    return static_cast<std::size_t>(bytes);
  }
  return 0;
}

FileBytes load_file(const std::string& path, std::size_t limit) {
  const std::string ext = lower_extension(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path + ": cannot open (" + std::strerror(errno) + ")");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw InputError(path + ": cannot stat (" + std::strerror(errno) + ")");
  if (S_ISDIR(st.st_mode)) throw InputError(path + ": is a directory");
  const bool regular = S_ISREG(st.st_mode);
  // The whole file is held in memory: refuse one larger than the limit before allocating.
  if (regular && static_cast<std::uintmax_t>(st.st_size) > limit)
    throw InputError(path + ": file of " + std::to_string(st.st_size) +
                     " bytes is larger than the memory limit of " + std::to_string(limit) +
                     " bytes");
  FileBytes out;
  bool head_checked = false;   // a stream's head (check_stream_head)
  std::size_t stream_end = 0;  // a stream's declared size, or 0
  try {
    // One byte more than a regular file's size, so its end is seen without a second buffer.
    std::size_t cap = regular ? static_cast<std::size_t>(st.st_size) + 1 : std::size_t{1} << 16;
    out.data.reset(new char[cap]);
    for (;;) {
      if (out.size == cap) {  // a stream, or a file that grew while read
        // A stream's buffer never exceeds the limit by more than a byte (more is refused below).
        const std::size_t grown = regular ? 2 * cap : std::min(2 * cap, std::max(limit, cap) + 1);
        std::unique_ptr<char[]> bigger(new char[grown]);
        std::memcpy(bigger.get(), out.data.get(), out.size);
        out.data = std::move(bigger);
        cap = grown;
      }
      std::size_t want = cap - out.size;
      if (stream_end > 0) want = std::min(want, stream_end - out.size);
      // A stream's STL header first, alone: its count bounds what follows.
      if (!regular && !head_checked && ext == ".stl" && out.size < 84)
        want = std::min(want, 84 - out.size);
      const ssize_t got = want == 0 ? 0 : ::read(fd, out.data.get() + out.size, want);
      if (got < 0) {
        if (errno == EINTR) continue;
        throw InputError(path + ": read error (" + std::strerror(errno) + ")");
      }
      if (got == 0) {
        if (!regular && !head_checked) check_stream_head(path, ext, out.view(), true, limit);
        break;
      }
      out.size += static_cast<std::size_t>(got);
      if (!regular && !head_checked &&
          (out.size >= kStreamHead || (ext == ".stl" && out.size >= 84) ||
           (ext == ".ply" && out.size >= 3))) {
        stream_end = check_stream_head(path, ext, out.view(), false, limit);
        // A PLY is checked again once its first kStreamHead bytes are in (its end_header).
        head_checked = ext != ".ply" || out.size >= kStreamHead ||
                       out.view().find("end_header") != std::string_view::npos;
      }
      if (!regular && out.size > limit)
        throw InputError(path + ": file larger than the memory limit of " + std::to_string(limit) +
                         " bytes");
    }
  } catch (const std::bad_alloc&) {
    throw InputError(path + ": out of memory while loading the file");
  }
  return out;
}

}  // namespace

Surface read_surface(const std::string& path, const ReadOptions& options, ReadReport* report) {
  const std::size_t limit = options.memory_limit != 0 ? options.memory_limit : available_memory();
  // Refuse unknown extensions before reading anything.
  const std::string ext = lower_extension(path);
  if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl" && ext != ".xyz")
    return read_guarded(path, {}, options, report, [] {});  // throws the extension error
  FileBytes data = load_file(path, limit);
  return read_guarded(path, data.view(), options, report, [&data] { data = FileBytes{}; });
}

Surface read_surface_from_memory(const std::string& name, const std::string& bytes,
                                 const ReadOptions& options, ReadReport* report) {
  return read_guarded(name, bytes, options, report, [] {});
}

}  // namespace curv
