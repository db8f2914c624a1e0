// read_mesh / write_mesh: dispatch on the extension, case-insensitively; unknown extensions
// are IoErrors naming them.
#include <io/mesh_file.hpp>
#include <io/obj.hpp>
#include <io/off.hpp>
#include <io/ply.hpp>

#include "mesh_test_util.hpp"

#include <gtest/gtest.h>

namespace {

TEST(MeshFile, ReadsEveryFormatByExtension) {
  mesh_test::expect_cube(msk::io::read_mesh(mesh_test::corpus("mesh/cube.obj")));
  mesh_test::expect_cube(msk::io::read_mesh(mesh_test::corpus("mesh/cube.off")));
  mesh_test::expect_cube(msk::io::read_mesh(mesh_test::corpus("mesh/cube_ascii.ply")));
  mesh_test::expect_cube_geometry(msk::io::read_mesh(mesh_test::corpus("mesh/cube_ascii.stl")));
  EXPECT_EQ(msk::io::read_mesh(mesh_test::corpus("vtp/shape_ascii.vtp")).mesh.triangle_count(), 9);
  const auto patella = mesh_test::data_root() / "lhdl-hip" / "meshes" / "_LHDL_hip_r_dataset.187.vtk";
  ASSERT_TRUE(std::filesystem::exists(patella)) << patella;
  const auto d = msk::io::read_mesh(patella, {.length_unit_m = 0.001});
  EXPECT_EQ(d.mesh.vertex_count(), 4502);
  EXPECT_EQ(d.mesh.triangle_count(), 9000);
}

TEST(MeshFile, ExtensionCaseDoesNotMatter) {
  mesh_test::TempDir tmp;
  std::filesystem::copy_file(mesh_test::corpus("mesh/cube.off"), tmp / "CUBE.OFF");
  mesh_test::expect_cube(msk::io::read_mesh(tmp / "CUBE.OFF"));
}

TEST(MeshFile, UnknownExtensionsAreNamed) {
  for (const char* name : {"mesh.xyz", "mesh", "mesh.vtp.gz"}) {
    try {
      msk::io::read_mesh(name);
      FAIL() << name;
    } catch (const msk::io::IoError& e) {
      const std::string ext = std::filesystem::path(name).extension().string();
      EXPECT_NE(std::string(e.what()).find("'" + ext + "'"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(msk::io::write_mesh("out.obj", msk::io::read_obj(mesh_test::corpus("mesh/cube.obj"))), msk::io::IoError);
}

TEST(MeshFile, WritesVtpStlAndVtkThatReadBack) {
  mesh_test::TempDir tmp;
  msk::io::PolyData cube = msk::io::read_off(mesh_test::corpus("mesh/cube.off"));
  cube.point_data = {{"id", 1, {0, 1, 2, 3, 4, 5, 6, 7}}};
  for (const char* name : {"c.vtp", "c.VTK"}) {
    msk::io::write_mesh(tmp / name, cube, {.vtp = {.compress = true}});
    const auto back = msk::io::read_mesh(tmp / name);
    mesh_test::expect_cube(back);
    EXPECT_EQ(back.point_data, cube.point_data) << name;
  }
  msk::io::write_mesh(tmp / "c.stl", cube);
  mesh_test::expect_cube_geometry(msk::io::read_mesh(tmp / "c.stl"));
}

}  // namespace
