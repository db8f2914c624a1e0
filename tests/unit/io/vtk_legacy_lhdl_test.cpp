// Every LHDL hip mesh ($MSK_DATA_ROOT/lhdl-hip/meshes): counts from the data README, topology
// as shipped and after repair, enclosed volume against the .nms SURFACE_MASS, genus.
#include <geometry/repair.hpp>
#include <geometry/validation.hpp>
#include <io/vtk_legacy.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace msk::io {
namespace {

namespace fs = std::filesystem;

/// One row of the data README's table, plus what repair leaves (see the expectations below).
struct LhdlMesh {
  int id;
  const char* structure;
  int64_t points, triangles;
  double volume_cm3;                // README, rounded to 0.1 cm^3
  int64_t non_manifold_as_shipped;  // README "topology as shipped"
  bool closed_manifold_after_repair;
  std::optional<int64_t> genus;  // after repair, when it is a closed oriented 2-manifold
  // What repair does (counted independently with a throw-away script over the raw files):
  // coincident duplicate points, repeated-index triangles after merging, opposite pairs.
  int64_t merged, repeated_index, opposite_pairs;
  int64_t self_intersecting_pairs;  // after repair, exact predicates
  int64_t unreferenced_as_shipped;   // points no triangle uses in the file
};

// 415 (psoas) and 523 (sacrum) keep one non-manifold edge after repair: four proper,
// non-coincident triangles meet there (two sheets pinched along an edge), which is not a flap.
const LhdlMesh kMeshes[] = {
    {123, "femur_r", 42502, 84998, 530.2, 0, true, 0, 0, 0, 0, 0, 1},
    {125, "tibia_r", 35002, 70000, 349.4, 0, true, 0, 0, 0, 0, 0, 0},
    {127, "fibula_r", 22502, 44998, 60.9, 0, true, 0, 0, 0, 0, 0, 1},
    {187, "patella_r", 4502, 9000, 16.8, 0, true, 0, 0, 0, 0, 0, 0},
    {312, "gluteus_maximus_r", 7502, 15000, 585.3, 0, true, 0, 0, 0, 0, 0, 0},
    {334, "gluteus_medius_r", 4002, 7980, 256.8, 1, true, 0, 1, 2, 1, 2, 10},
    {365, "iliacus_r", 4002, 7966, 95.2, 1, true, 0, 1, 2, 3, 14, 17},
    {415, "psoas_major_r", 4001, 7946, 103.5, 3, false, std::nullopt, 2, 4, 2, 24, 25},
    {523, "sacrum", 44964, 89980, 245.7, 2, false, std::nullopt, 3, 8, 1, 11, 11},
    {524, "iliac_bone_l", 45000, 89998, 364.0, 0, true, 1, 0, 0, 0, 0, 1},
    {525, "iliac_bone_r", 45000, 89996, 346.5, 1, true, 1, 1, 2, 1, 0, 2},
};

std::optional<fs::path> lhdl_dir() {
  const char* root = std::getenv("MSK_DATA_ROOT");
  if (root == nullptr) return std::nullopt;
  const fs::path dir = fs::path(root) / "lhdl-hip";
  if (!fs::is_directory(dir / "meshes")) return std::nullopt;
  return dir;
}

/// SURFACE_MASS (mm^3) of the surface whose data file is _LHDL_hip_r_dataset.<id>.vtk, by a
/// string scan of the .nms: the tag sits in the surface node, before its <URL>. Only the bone
/// surfaces carry one.
std::optional<double> surface_mass(const fs::path& nms, int id) {
  std::ifstream in(nms, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const std::string url = "<URL>_LHDL_hip_r_dataset." + std::to_string(id) + ".vtk</URL>";
  const size_t url_at = text.find(url);
  if (url_at == std::string::npos) return std::nullopt;
  const size_t node = text.rfind("Type=\"albaVMESurface\"", url_at);
  if (node == std::string::npos) return std::nullopt;
  const size_t tag = text.find("Name=\"SURFACE_MASS\"", node);
  if (tag == std::string::npos || tag > url_at) return std::nullopt;
  const size_t open = text.find("<TC>", tag);
  const size_t close = text.find("</TC>", open);
  if (open == std::string::npos || close == std::string::npos || close > url_at) return std::nullopt;
  return std::stod(text.substr(open + 4, close - open - 4));
}

class Lhdl : public ::testing::TestWithParam<LhdlMesh> {};

TEST_P(Lhdl, CountsTopologyVolume) {
  const auto dir = lhdl_dir();
  if (!dir) GTEST_FAIL() << "MSK_DATA_ROOT/lhdl-hip/meshes not present";
  const LhdlMesh& e = GetParam();
  const fs::path file = *dir / "meshes" / ("_LHDL_hip_r_dataset." + std::to_string(e.id) + ".vtk");

  const auto t0 = std::chrono::steady_clock::now();
  PolyData data = read_vtk_legacy(file, {.length_unit_m = 0.001});
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_EQ(data.mesh.vertex_count(), e.points);
  EXPECT_EQ(data.mesh.triangle_count(), e.triangles);
  EXPECT_TRUE(data.point_data.empty());
  EXPECT_TRUE(data.cell_data.empty());

  const geometry::MeshReport shipped = geometry::validate(data.mesh, {.self_intersections = false});
  EXPECT_EQ(shipped.non_manifold_edge_count, e.non_manifold_as_shipped);
  EXPECT_EQ(shipped.boundary_edge_count, 0);
  EXPECT_EQ(shipped.unreferenced_vertex_count, e.unreferenced_as_shipped);
  EXPECT_EQ(shipped.closed_two_manifold(), e.non_manifold_as_shipped == 0);

  geometry::TriangleMesh mesh = data.mesh;
  const geometry::RepairReport repaired = geometry::repair(mesh);
  const auto t2 = std::chrono::steady_clock::now();
  const geometry::MeshReport r = geometry::validate(mesh);
  const auto t3 = std::chrono::steady_clock::now();
  EXPECT_EQ(repaired.merged_vertices, e.merged);
  EXPECT_EQ(repaired.repeated_index_triangles, e.repeated_index);
  EXPECT_EQ(repaired.zero_area_triangles, 0);
  EXPECT_EQ(repaired.duplicate_triangles, 0);
  EXPECT_EQ(repaired.opposite_pairs, e.opposite_pairs);
  EXPECT_EQ(repaired.unreferenced_vertices + mesh.vertex_count() + repaired.merged_vertices, e.points);
  EXPECT_EQ(mesh.triangle_count(), e.triangles - repaired.removed_triangles());
  EXPECT_EQ(r.self_intersecting_pair_count, e.self_intersecting_pairs);
  EXPECT_EQ(r.closed_two_manifold(), e.closed_manifold_after_repair) << geometry::to_text(r);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.unreferenced_vertex_count, 0);
  EXPECT_EQ(r.repeated_index_triangle_count, 0);
  EXPECT_EQ(r.zero_area_triangle_count, 0);
  EXPECT_EQ(r.duplicate_triangle_count, 0);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_GT(r.volume_m3, 0);
  EXPECT_EQ(r.outward_oriented, e.closed_manifold_after_repair);
  EXPECT_EQ(r.genus, e.genus);
  EXPECT_EQ(r.connected_components, 1);
  if (!e.closed_manifold_after_repair) {
    EXPECT_EQ(r.non_manifold_edge_count, 1);
  }
  // Repair removes exactly the flaps: the shipped volume stays (the flaps enclose nothing).
  EXPECT_NEAR(r.volume_m3, shipped.volume_m3, 1e-12 * shipped.volume_m3);

  const double volume_mm3 = r.volume_m3 * 1e9;
  EXPECT_NEAR(volume_mm3 / 1000.0, e.volume_cm3, 0.05 + 1e-9);  // README rounds to 0.1 cm^3
  const auto mass = surface_mass(*dir / "_LHDL_hip_r_dataset.nms", e.id);
  double relative = std::nan("");
  if (mass) {
    relative = std::abs(volume_mm3 - *mass) / *mass;
    EXPECT_LT(relative, 1e-6) << "volume " << volume_mm3 << " mm^3, SURFACE_MASS " << *mass;
  }
  const auto seconds = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  std::printf(
      "LHDL %d %-18s read %.3f s, repair+validate %.3f s (validate %.3f s); merged %lld, repeated %lld, opposite "
      "pairs %lld, unreferenced %lld; non-manifold edges %lld -> %lld; self-intersecting pairs %lld; chi %lld; "
      "volume %.4f mm^3 (SURFACE_MASS %s, rel. error %.2e)\n",
      e.id, e.structure, seconds(t0, t1), seconds(t1, t3), seconds(t2, t3),
      static_cast<long long>(repaired.merged_vertices), static_cast<long long>(repaired.repeated_index_triangles),
      static_cast<long long>(repaired.opposite_pairs), static_cast<long long>(repaired.unreferenced_vertices),
      static_cast<long long>(shipped.non_manifold_edge_count), static_cast<long long>(r.non_manifold_edge_count),
      static_cast<long long>(r.self_intersecting_pair_count.value_or(-1)),
      static_cast<long long>(r.euler_characteristic), volume_mm3, mass ? std::to_string(*mass).c_str() : "absent",
      relative);
}

TEST_P(Lhdl, BinaryAndAsciiRoundTrip) {
  const auto dir = lhdl_dir();
  if (!dir) GTEST_FAIL() << "MSK_DATA_ROOT/lhdl-hip/meshes not present";
  const LhdlMesh& e = GetParam();
  const fs::path file = *dir / "meshes" / ("_LHDL_hip_r_dataset." + std::to_string(e.id) + ".vtk");
  const PolyData mm = read_vtk_legacy(file);  // file units: float values exactly
  for (const bool binary : {true, false})
    for (const bool single : {true, false}) {
      const auto bytes = format_vtk_legacy(mm, {.binary = binary, .single_precision = single});
      const PolyData back = parse_vtk_legacy(bytes, "copy.vtk");
      EXPECT_TRUE(back.mesh.vertices == mm.mesh.vertices) << "binary " << binary << " single " << single;
      EXPECT_TRUE(back.mesh.triangles == mm.mesh.triangles) << "binary " << binary << " single " << single;
    }
}

INSTANTIATE_TEST_SUITE_P(Meshes, Lhdl, ::testing::ValuesIn(kMeshes),
                         [](const ::testing::TestParamInfo<LhdlMesh>& info) {
                           return std::to_string(info.param.id) + "_" + info.param.structure;
                         });

TEST(LhdlNms, BonesCarrySurfaceMassMusclesDoNot) {
  const auto dir = lhdl_dir();
  if (!dir) GTEST_FAIL() << "MSK_DATA_ROOT/lhdl-hip not present";
  const fs::path nms = *dir / "_LHDL_hip_r_dataset.nms";
  for (int id : {123, 125, 127, 187, 523, 524, 525}) EXPECT_TRUE(surface_mass(nms, id).has_value()) << id;
  for (int id : {312, 334, 365, 415}) EXPECT_FALSE(surface_mass(nms, id).has_value()) << id;
  EXPECT_DOUBLE_EQ(*surface_mass(nms, 523), 245719.1866853262);
}

}  // namespace
}  // namespace msk::io
