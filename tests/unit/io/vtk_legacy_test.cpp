// The legacy VTK reader and writer on hand-written files: layouts, cell kinds, attributes,
// round trips. The real LHDL meshes are in vtk_legacy_lhdl_test.cpp, malformed input in
// vtk_legacy_malformed_test.cpp.
#include <io/vtk_legacy.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace msk::io {
namespace {

std::span<const std::byte> bytes_of(const std::string& s) { return std::as_bytes(std::span(s.data(), s.size())); }

PolyData parse(const std::string& text, const MeshReadOptions& options = {}) {
  return parse_vtk_legacy(bytes_of(text), "test.vtk", options);
}

std::vector<std::array<int32_t, 3>> rows(const geometry::TriangleMatrix& t) {
  std::vector<std::array<int32_t, 3>> out;
  for (Eigen::Index i = 0; i < t.rows(); ++i) out.push_back({t(i, 0), t(i, 1), t(i, 2)});
  return out;
}

const DataArray* find(const std::vector<DataArray>& arrays, const std::string& name) {
  for (const DataArray& a : arrays)
    if (a.name == name) return &a;
  return nullptr;
}

// Six points; a vertex cell, a line, a triangle, a quad, and a strip; cell and point data.
const std::string kAscii =
    "# vtk DataFile Version 3.0\n"
    "hand written\n"
    "\n"
    "\n"
    "ASCII\n"
    "DATASET POLYDATA\n"
    "POINTS 7 float\n"
    "0 0 0  1 0 0  1 1 0\n"
    "0 1 0  0 0 1  1 0 1\n"
    "9 9 9\n"  // unused
    "VERTICES 1 2\n"
    "1 6\n"
    "LINES 1 3\n"
    "2 0 4\n"
    "POLYGONS 2 9\n"
    "3 0 2 1\n"
    "4 0 3 2 1\n"
    "TRIANGLE_STRIPS 1 6\n"
    "5 0 1 4 5 2\n"
    "\n"
    "CELL_DATA 5\n"
    "SCALARS id int 1\n"
    "LOOKUP_TABLE default\n"
    "10 20 30 40 50\n"
    "POINT_DATA 7\n"
    "VECTORS velocity%20m/s double\n"
    "1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21\n"
    "FIELD FieldData 1\n"
    "pressure 1 7 float\n"
    "0.5 1.5 2.5 3.5 4.5 5.5 6.5\n";

TEST(VtkLegacy, AsciiCellsAndAttributes) {
  const PolyData d = parse(kAscii);
  EXPECT_EQ(d.mesh.vertex_count(), 7);
  EXPECT_EQ(d.mesh.vertices(6, 0), 9.0);
  // Triangle; quad fan (0 3 2)(0 2 1); strip (0 1 4)(4 1 5)(4 5 2).
  using T = std::array<int32_t, 3>;
  EXPECT_EQ(rows(d.mesh.triangles),
            (std::vector<T>{{0, 2, 1}, {0, 3, 2}, {0, 2, 1}, {0, 1, 4}, {4, 1, 5}, {4, 5, 2}}));
  const DataArray* id = find(d.cell_data, "id");
  ASSERT_NE(id, nullptr);
  // Cells are numbered vertices, lines, polygons, strips: the triangles come from cells 2, 3, 3, 4, 4, 4.
  EXPECT_EQ(id->values, (std::vector<double>{30, 40, 40, 50, 50, 50}));
  const DataArray* velocity = find(d.point_data, "velocity m/s");
  ASSERT_NE(velocity, nullptr);
  EXPECT_EQ(velocity->components, 3);
  EXPECT_EQ(velocity->values.size(), 21u);
  EXPECT_EQ(velocity->values[20], 21.0);
  const DataArray* pressure = find(d.point_data, "pressure");
  ASSERT_NE(pressure, nullptr);
  EXPECT_EQ(pressure->values[6], 6.5);
}

TEST(VtkLegacy, UnitScaling) {
  const PolyData d = parse(kAscii, {.length_unit_m = 0.001});
  EXPECT_DOUBLE_EQ(d.mesh.vertices(6, 2), 0.009);
  EXPECT_THROW(parse(kAscii, {.length_unit_m = 0}), std::invalid_argument);
  EXPECT_THROW(parse(kAscii, {.length_unit_m = -1}), std::invalid_argument);
}

TEST(VtkLegacy, AsciiFloatDataAreParsedAsFloat) {
  const PolyData d = parse("# vtk DataFile Version 3.0\nf\nASCII\nDATASET POLYDATA\nPOINTS 1 float\n0.1 +2 -3e-2\n"
                           "POINT_DATA 1\nSCALARS s double\nLOOKUP_TABLE default\n0.1\n");
  EXPECT_EQ(d.mesh.vertices(0, 0), static_cast<double>(0.1f));
  EXPECT_EQ(d.mesh.vertices(0, 1), 2.0);
  EXPECT_EQ(d.mesh.vertices(0, 2), static_cast<double>(-3e-2f));
  EXPECT_EQ(d.point_data.at(0).values.at(0), 0.1);
}

TEST(VtkLegacy, CrLfAndEmptyTitle) {
  std::string text;
  for (char c : std::string("# vtk DataFile Version 2.0\n\nASCII\nDATASET POLYDATA\nPOINTS 3 double\n"
                            "0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 0 1 2\nCELL_DATA 1\nPOINT_DATA 3\n")) {
    if (c == '\n') text += '\r';
    text += c;
  }
  const PolyData d = parse(text);
  EXPECT_EQ(d.mesh.triangle_count(), 1);
  EXPECT_TRUE(d.cell_data.empty());
  EXPECT_TRUE(d.point_data.empty());
}

TEST(VtkLegacy, Version5OffsetsAndMetadata) {
  const std::string text =
      "# vtk DataFile Version 5.1\nvtk output\nASCII\nDATASET POLYDATA\n"
      "POINTS 5 float\n0 0 0 1 0 0 1 1 0 0 1 0 0.5 0.5 1\n"
      "METADATA\nINFORMATION 0\n\n"
      "POLYGONS 3 7\nOFFSETS vtktypeint64\n0 4 7\nCONNECTIVITY vtktypeint64\n0 3 2 1 0 1 4\n"
      "CELL_DATA 2\nFIELD FieldData 1\nquality 1 2 double\n0.25 0.75\n"
      "METADATA\nINFORMATION 1\nNAME L2_NORM_RANGE LOCATION vtkDataArray\nDATA 2 0.25 0.75\n\n";
  const PolyData d = parse(text);
  using T = std::array<int32_t, 3>;
  EXPECT_EQ(rows(d.mesh.triangles), (std::vector<T>{{0, 3, 2}, {0, 2, 1}, {0, 1, 4}}));
  ASSERT_EQ(d.cell_data.size(), 1u);
  EXPECT_EQ(d.cell_data[0].values, (std::vector<double>{0.25, 0.25, 0.75}));
}

TEST(VtkLegacy, EmptyAndNoArrays) {
  const PolyData d = parse("# vtk DataFile Version 3.0\nempty\nASCII\nDATASET POLYDATA\nPOINTS 0 float\n");
  EXPECT_EQ(d.mesh.vertex_count(), 0);
  EXPECT_EQ(d.mesh.triangle_count(), 0);
}

TEST(VtkLegacy, OtherAttributeKinds) {
  const std::string text =
      "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n"
      "POLYGONS 1 4\n3 0 1 2\nPOINT_DATA 3\n"
      "NORMALS n float\n0 0 1 0 0 1 0 0 1\n"
      "TEXTURE_COORDINATES uv 2 float\n0 0 1 0 0 1\n"
      "COLOR_SCALARS rgb 3\n1 0 0 0 1 0 0 0 1\n"
      "LOOKUP_TABLE colours 2\n0 0 0 1 1 1 1 1\n"
      "SCALARS two float 2\n1 2 3 4 5 6\n"  // no LOOKUP_TABLE line
      "GLOBAL_IDS ids int\n7 8 9\n"
      "CELL_DATA 1\nTENSORS t double\n1 0 0 0 1 0 0 0 1\n";
  const PolyData d = parse(text);
  ASSERT_EQ(d.point_data.size(), 5u);
  EXPECT_EQ(find(d.point_data, "uv")->components, 2);
  EXPECT_EQ(find(d.point_data, "rgb")->values[4], 1.0);
  EXPECT_EQ(find(d.point_data, "two")->components, 2);
  EXPECT_EQ(find(d.point_data, "ids")->values[2], 9.0);
  ASSERT_EQ(d.cell_data.size(), 1u);
  EXPECT_EQ(d.cell_data[0].components, 9);
}

PolyData sample() {
  PolyData d;
  d.mesh.vertices.resize(5, 3);
  d.mesh.vertices << 0, 0, 0, 1.0 / 3.0, 0, 0, 0, 1e-300, 0, 0, 0, -2.5e12, 7, 7, 7;
  d.mesh.triangles.resize(4, 3);
  d.mesh.triangles << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  d.point_data.push_back({"temperature K", 1, {1, 2, 3, 4, 0.1}});
  d.point_data.push_back({"flow%", 2, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}});
  d.cell_data.push_back({"label", 1, {-1, 0.5, 1e-20, 3}});
  return d;
}

void expect_same(const PolyData& a, const PolyData& b) {
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.point_data, b.point_data);
  EXPECT_EQ(a.cell_data, b.cell_data);
}

TEST(VtkLegacy, RoundTripBinaryAndAsciiAreExact) {
  const PolyData d = sample();
  for (const bool binary : {true, false}) {
    const std::vector<std::byte> bytes = format_vtk_legacy(d, {.binary = binary});
    SCOPED_TRACE(binary ? "binary" : "ascii");
    expect_same(parse_vtk_legacy(bytes, "round.vtk"), d);
  }
}

TEST(VtkLegacy, RoundTripSinglePrecisionAndUnits) {
  PolyData d = sample();
  d.mesh.vertices << 0, 0, 0, 0.25, 0, 0, 0, 1.5, 0, 0, 0, -3, 7, 7, 7;  // float-exact
  for (const bool binary : {true, false}) {
    const auto bytes = format_vtk_legacy(d, {.binary = binary, .single_precision = true, .length_unit_m = 0.5});
    const PolyData back = parse_vtk_legacy(bytes, "float.vtk", {.length_unit_m = 0.5});
    EXPECT_EQ(back.mesh.vertices, d.mesh.vertices);
    EXPECT_EQ(back.cell_data[0].values[1], 0.5);
  }
}

TEST(VtkLegacy, WriterRejectsInconsistentData) {
  PolyData d = sample();
  d.point_data[0].values.pop_back();
  EXPECT_THROW(format_vtk_legacy(d), std::invalid_argument);
  PolyData e = sample();
  e.mesh.triangles(0, 0) = 5;
  EXPECT_THROW(format_vtk_legacy(e), std::invalid_argument);
  PolyData f = sample();
  f.cell_data[0].name.clear();
  EXPECT_THROW(format_vtk_legacy(f), std::invalid_argument);
}

TEST(VtkLegacy, FileRoundTripAndMissingFile) {
  const auto path = std::filesystem::temp_directory_path() / ("msk_vtk_legacy_test_" + std::to_string(::getpid()) + ".vtk");
  write_vtk_legacy(path, sample());
  expect_same(read_vtk_legacy(path), sample());
  std::filesystem::remove(path);
  EXPECT_THROW(read_vtk_legacy(path), IoError);
  EXPECT_THROW(write_vtk_legacy("/nonexistent-dir/x.vtk", sample()), IoError);
}

}  // namespace
}  // namespace msk::io
