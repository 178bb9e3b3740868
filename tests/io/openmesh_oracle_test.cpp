// OpenMesh as an oracle: on valid files OpenMesh reads correctly, curv::read_surface must agree
// with it on vertex count, positions (vertex i against vertex i), polygon count and the corners of
// every polygon (as a cyclic sequence). OpenMesh stores positions in float when it parses text, so
// ascii positions agree to float rounding; binary float files agree exactly.
#include "curv/io/read.h"
#include "support/test_support.h"

#include <gtest/gtest.h>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OmMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

// One float ulp, relative: OpenMesh's text readers go through float.
constexpr double kFloatRelative = 1.0 / (1 << 23);

// The corners of every input polygon, rebuilt from the fan triangles and face_source.
std::vector<std::vector<int>> polygons_of(const curv::Surface& s) {
  std::vector<std::vector<int>> polys(s.input_face_count);
  for (std::size_t t = 0; t < s.faces.size(); ++t) {
    auto& p = polys[s.face_source[t]];
    if (p.empty()) p = {s.faces[t][0], s.faces[t][1]};
    p.push_back(s.faces[t][2]);
  }
  return polys;
}

bool same_cycle(const std::vector<int>& a, const std::vector<int>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t shift = 0; shift < a.size(); ++shift) {
    bool ok = true;
    for (std::size_t i = 0; i < a.size() && ok; ++i) ok = a[i] == b[(i + shift) % b.size()];
    if (ok) return true;
  }
  return false;
}

void compare_with_openmesh(const fs::path& path) {
  SCOPED_TRACE(path.string());
  const curv::Surface ours = curv::read_surface(path.string());
  OmMesh om;
  omerr().disable();  // OpenMesh's own chatter about obj_info and unknown elements
  omlog().disable();
  OpenMesh::IO::Options opt;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(om, path.string(), opt)) << "OpenMesh cannot read it";
  ASSERT_EQ(static_cast<int>(om.n_vertices()), ours.num_vertices());
  int worst = -1;
  double worst_rel = 0;
  for (int i = 0; i < ours.num_vertices(); ++i) {
    const auto& q = om.point(OmMesh::VertexHandle(i));
    for (int k = 0; k < 3; ++k) {
      const double a = ours.positions[i][k], b = q[k];
      const double rel = a == b ? 0.0 : std::abs(a - b) / std::max(std::abs(a), 1e-300);
      if (rel > worst_rel) {
        worst_rel = rel;
        worst = i;
      }
    }
  }
  EXPECT_LE(worst_rel, kFloatRelative) << "vertex " << worst;
  if (!ours.is_mesh()) {
    EXPECT_EQ(om.n_faces(), 0u);
    return;
  }
  ASSERT_EQ(static_cast<int>(om.n_faces()), ours.input_face_count);
  const auto polys = polygons_of(ours);
  int mismatched = 0;
  for (const auto fh : om.faces()) {
    std::vector<int> corners;
    for (const auto vh : om.fv_range(fh)) corners.push_back(vh.idx());
    if (!same_cycle(corners, polys[fh.idx()])) ++mismatched;
  }
  EXPECT_EQ(mismatched, 0);
}

}  // namespace

TEST(OpenMeshOracle, SmallValidFilesAgree) {
  // off_with_comments.off is left out on purpose: OpenMesh 9.0 returns an empty mesh for it.
  // cube_quads_binary_be.ply too: OpenMesh 9.0 cannot skip its binary range_grid element and
  // drops all faces. kitten_normals.xyz: OpenMesh has no XYZ reader.
  const fs::path dir = curv::test::test_data_dir() / "valid";
  for (const char* name :
       {"tetra.off", "cube_quads.obj", "tetra_extra_props.ply", "scan_range_grid.ply",
        "tetra_binary_le.ply", "cube_quads_binary_be_extra_props.ply", "cube_binary.stl"})
    compare_with_openmesh(dir / name);
}

TEST(OpenMeshOracle, SharedMeshesAgree) {
  CURV_REQUIRE_SHARED_DATA();
  // Every file of shared/data that OpenMesh 9.0 reads correctly. Left out: cow_sugcon.obj (its
  // pinched non-manifold vertex makes OpenMesh add 12 duplicate vertices: 2,915 instead of 2,903,
  // so its indices no longer match the file) and armadillo_cc2_synthetic.ply (only for time; the
  // table test covers it). XYZ clouds: OpenMesh has no XYZ reader.
  const fs::path dir = curv::test::shared_data_dir();
  for (const char* name :
       {"meshes/fandisk.off", "meshes/fandisk_noisy0.1.off", "meshes/max_planck_decimated.obj",
        "meshes/cgal_joint.off", "meshes/cgal_turbine.off", "meshes/rocker_arm.off",
        "meshes/nefertiti_lowres.obj", "meshes/stanford_bunny_bun_zipper.ply",
        "meshes/stanford_dragon_vrip.ply", "meshes/trimesh_featuretype.stl",
        "clouds/stanford_bunny_scan_bun000.ply", "clouds/stanford_bunny_10scans_registered.ply"})
    compare_with_openmesh(dir / name);
}
