// VTP reading and writing: every gait2392 geometry file against an independent scan of its
// ASCII text, every layout of the synthetic corpus, and write→read round trips.
#include <io/vtp.hpp>

#include "mesh_test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <numbers>
#include <sstream>

namespace {

using mesh_test::read_text;
using msk::io::DataArray;
using msk::io::PolyData;
using msk::io::VtpEncoding;
using msk::io::VtpWriteOptions;

// --- Independent scan of an ASCII .vtp: attribute values and the numbers of one array ---

uint64_t attribute(const std::string& text, const std::string& name) {
  const std::size_t at = text.find(name + "=\"");
  EXPECT_NE(at, std::string::npos) << name;
  return std::stoull(text.substr(at + name.size() + 2));
}

// The numbers inside the first DataArray whose start tag contains `marker` (after `from`).
std::vector<double> numbers_of(const std::string& text, const std::string& marker, const std::string& from = "") {
  const std::size_t base = from.empty() ? 0 : text.find(from);
  const std::size_t tag = text.find(marker, base);
  EXPECT_NE(tag, std::string::npos) << marker;
  const std::size_t open = text.find('>', tag) + 1;
  const std::size_t close = text.find("</DataArray>", open);
  std::istringstream in(text.substr(open, close - open));
  std::vector<double> out;
  for (double v = 0; in >> v;) out.push_back(v);
  return out;
}

std::vector<std::filesystem::path> gait_geometry() {
  const auto dir = mesh_test::data_root() / "gait2392-subject01" / "geometry";
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".vtp") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(VtpGait2392, EveryGeometryFileMatchesAnIndependentScan) {
  const auto files = gait_geometry();
  ASSERT_FALSE(files.empty()) << "no .vtp under $MSK_DATA_ROOT/gait2392-subject01/geometry (MSK_DATA_ROOT="
                              << mesh_test::data_root() << ")";
  std::size_t quads = 0, larger = 0;
  for (const auto& path : files) {
    SCOPED_TRACE(path.filename().string());
    const std::string text = read_text(path);
    const uint64_t points = attribute(text, "NumberOfPoints");
    const uint64_t polys = attribute(text, "NumberOfPolys");
    const std::vector<double> offsets = numbers_of(text, "Name=\"offsets\"", "<Polys>");
    const std::vector<double> xyz = numbers_of(text, "<DataArray", "<Points>");
    ASSERT_EQ(offsets.size(), polys);
    ASSERT_EQ(xyz.size(), 3 * points);
    uint64_t triangles = 0;
    double prev = 0;
    for (const double o : offsets) {
      const auto n = static_cast<uint64_t>(o - prev);
      triangles += n >= 3 ? n - 2 : 0;
      quads += n == 4 ? 1 : 0;
      larger += n > 4 ? 1 : 0;
      prev = o;
    }
    const PolyData d = msk::io::read_vtp(path);
    EXPECT_EQ(static_cast<uint64_t>(d.mesh.vertex_count()), points);
    EXPECT_EQ(static_cast<uint64_t>(d.mesh.triangle_count()), triangles);
    EXPECT_NO_THROW(d.mesh.check());
    // Coordinates are Float32 in the file: equal to the text's values rounded to float.
    for (std::size_t i = 0; i < xyz.size(); i += 97)
      EXPECT_EQ(d.mesh.vertices.data()[i], static_cast<double>(static_cast<float>(xyz[i]))) << "value " << i;
    const PolyData mm = msk::io::read_vtp(path, {.length_unit_m = 0.001});
    EXPECT_DOUBLE_EQ(mm.mesh.vertices(0, 0), d.mesh.vertices(0, 0) * 0.001);
  }
  EXPECT_GT(quads, 0U) << "the README says the polygons include quads";
  std::cout << files.size() << " gait2392 meshes: " << quads << " quads, " << larger
            << " polygons of more than 4 points\n";
}

// --- Synthetic meshes ---

// A torus of nu × nv quads split into triangles, with point and cell data.
PolyData torus(int nu, int nv) {
  PolyData d;
  d.mesh.vertices.resize(nu * nv, 3);
  d.mesh.triangles.resize(2 * nu * nv, 3);
  DataArray temp{"temperature", 1, {}}, normal{"normal", 3, {}}, region{"region", 1, {}};
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
      d.mesh.vertices.row(i * nv + j) << (0.1 + 0.03 * std::cos(v)) * std::cos(u),
          (0.1 + 0.03 * std::cos(v)) * std::sin(u), 0.03 * std::sin(v);
      temp.values.push_back(36.6 + std::sin(u) / 3.0);
      for (const double c : {std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)})
        normal.values.push_back(c);
      const int a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv,
                e = i * nv + (j + 1) % nv;
      d.mesh.triangles.row(2 * a) << a, b, c;
      d.mesh.triangles.row(2 * a + 1) << a, c, e;
      region.values.push_back(i % 7);
      region.values.push_back(1e-300 * j);
    }
  d.point_data = {temp, normal};
  d.cell_data = {region};
  return d;
}
void expect_identical(const PolyData& a, const PolyData& b) {
  ASSERT_EQ(a.mesh.vertices.rows(), b.mesh.vertices.rows());
  ASSERT_EQ(a.mesh.triangles.rows(), b.mesh.triangles.rows());
  EXPECT_TRUE(a.mesh.vertices == b.mesh.vertices);
  EXPECT_TRUE(a.mesh.triangles == b.mesh.triangles);
  EXPECT_EQ(a.point_data, b.point_data);
  EXPECT_EQ(a.cell_data, b.cell_data);
}

TEST(VtpRoundTrip, EveryEncodingHeaderAndCompressionIsExact) {
  const PolyData d = torus(40, 24);
  for (const auto enc : {VtpEncoding::appended_raw, VtpEncoding::appended_base64, VtpEncoding::inline_base64})
    for (const bool compress : {false, true})
      for (const bool h64 : {false, true}) {
        SCOPED_TRACE(std::to_string(static_cast<int>(enc)) + (compress ? " zlib" : " raw") +
                     (h64 ? " UInt64" : " UInt32"));
        const VtpWriteOptions o{.compress = compress, .block_size = 1000, .encoding = enc, .header_uint64 = h64};
        const auto bytes = msk::io::encode_vtp(d, o);
        expect_identical(msk::io::parse_vtp(bytes, "mem.vtp"), d);
      }
}

TEST(VtpRoundTrip, FilesRawAndZlibFloat64) {
  mesh_test::TempDir tmp;
  const PolyData d = torus(100, 60);
  for (const bool compress : {false, true}) {
    const auto path = tmp / (compress ? "zlib.vtp" : "raw.vtp");
    msk::io::write_vtp(path, d, {.compress = compress});
    expect_identical(msk::io::read_vtp(path), d);
  }
  EXPECT_LT(std::filesystem::file_size(tmp / "zlib.vtp"), std::filesystem::file_size(tmp / "raw.vtp"));
}

TEST(VtpRoundTrip, Float32PointsAreRoundedOnce) {
  const PolyData d = torus(10, 8);
  const PolyData r =
      msk::io::parse_vtp(msk::io::encode_vtp(d, {.point_precision = msk::io::PointPrecision::float32}), "f.vtp");
  for (Eigen::Index i = 0; i < d.mesh.vertices.size(); ++i)
    EXPECT_EQ(r.mesh.vertices.data()[i], static_cast<double>(static_cast<float>(d.mesh.vertices.data()[i])));
  EXPECT_EQ(r.point_data, d.point_data);
}

TEST(VtpRoundTrip, LengthUnitScalesBothWays) {
  const PolyData d = torus(6, 5);
  const auto bytes = msk::io::encode_vtp(d, {.length_unit_m = 0.001});
  const PolyData mm = msk::io::parse_vtp(bytes, "mm.vtp");
  EXPECT_NEAR(mm.mesh.vertices(0, 0), d.mesh.vertices(0, 0) * 1000, 1e-12);
  const PolyData m = msk::io::parse_vtp(bytes, "mm.vtp", {.length_unit_m = 0.001});
  EXPECT_TRUE(m.mesh.vertices.isApprox(d.mesh.vertices, 1e-15));
  EXPECT_THROW(msk::io::parse_vtp(bytes, "mm.vtp", {.length_unit_m = 0}), std::invalid_argument);
}

TEST(VtpRoundTrip, EmptyMesh) {
  const PolyData empty;
  for (const bool compress : {false, true}) {
    const PolyData r = msk::io::parse_vtp(msk::io::encode_vtp(empty, {.compress = compress}), "e.vtp");
    EXPECT_EQ(r.mesh.vertex_count(), 0);
    EXPECT_EQ(r.mesh.triangle_count(), 0);
  }
}

TEST(VtpRoundTrip, GaitFilesRewrittenRawAndZlib) {
  for (const auto& path : gait_geometry()) {
    SCOPED_TRACE(path.filename().string());
    const PolyData d = msk::io::read_vtp(path);
    for (const bool compress : {false, true})
      expect_identical(msk::io::parse_vtp(msk::io::encode_vtp(d, {.compress = compress}), "re.vtp"), d);
  }
}

TEST(VtpWrite, RejectsInconsistentDataAndReportsUnwritablePaths) {
  PolyData d = torus(4, 4);
  d.point_data[0].values.pop_back();
  EXPECT_THROW(msk::io::encode_vtp(d), std::invalid_argument);
  d = torus(4, 4);
  d.mesh.triangles(3, 1) = 999;
  EXPECT_THROW(msk::io::encode_vtp(d), std::invalid_argument);
  d = torus(4, 4);
  d.cell_data.push_back(d.cell_data[0]);
  EXPECT_THROW(msk::io::encode_vtp(d), std::invalid_argument);
  EXPECT_THROW(msk::io::encode_vtp(torus(4, 4), {.block_size = 0}), std::invalid_argument);
  try {
    msk::io::write_vtp("/nonexistent-dir/x.vtp", torus(4, 4));
    FAIL() << "no IoError";
  } catch (const msk::io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.vtp"), std::string::npos);
  }
}

// --- The synthetic corpus (corpus/vtp/make_vtp_corpus.py): one shape in every layout ---

void expect_shape(const PolyData& d, int copies) {
  const std::vector<std::array<int, 3>> tris = {{0, 3, 2}, {0, 2, 1}, {4, 5, 6}, {4, 6, 7}, {4, 7, 8},
                                                {0, 1, 5}, {1, 2, 5}, {5, 2, 6}, {5, 6, 7}};
  const std::vector<double> cellid = {12, 12, 13, 13, 13, 14, 15, 15, 15};
  ASSERT_EQ(d.mesh.vertex_count(), 9 * copies);
  ASSERT_EQ(d.mesh.triangle_count(), 9 * copies);
  for (int c = 0; c < copies; ++c)
    for (int t = 0; t < 9; ++t)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(d.mesh.triangles(9 * c + t, k), tris[t][k] + 9 * c) << "triangle " << t;
  EXPECT_EQ(d.mesh.vertices.row(8), Eigen::RowVector3d(0.5, 0.5, 2).eval());
  EXPECT_EQ(d.mesh.vertices.row(6), Eigen::RowVector3d(1, 1, 1).eval());
  ASSERT_EQ(d.point_data.size(), 2U);
  EXPECT_EQ(d.point_data[0].name, "temp");
  EXPECT_EQ(d.point_data[1].name, "vec");
  EXPECT_EQ(d.point_data[1].components, 3);
  for (int i = 0; i < 9 * copies; ++i) {
    EXPECT_EQ(d.point_data[0].values[i], 0.5 * (i % 9));
    EXPECT_EQ(d.point_data[1].values[3 * i + 2], 2.0 * (i % 9));
  }
  ASSERT_EQ(d.cell_data.size(), 1U);
  EXPECT_EQ(d.cell_data[0].name, "cellid");
  for (int t = 0; t < 9 * copies; ++t) EXPECT_EQ(d.cell_data[0].values[t], cellid[t % 9]);
}

TEST(VtpCorpus, EveryLayoutGivesTheSameShape) {
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(mesh_test::corpus("vtp"))) {
    if (e.path().extension() != ".vtp") continue;
    SCOPED_TRACE(e.path().filename().string());
    ++files;
    expect_shape(msk::io::read_vtp(e.path()), e.path().filename() == "shape_two_pieces.vtp" ? 2 : 1);
  }
  EXPECT_EQ(files, 8);
}

TEST(Pvd, WriteThenReadGivesTheEntries) {
  mesh_test::TempDir tmp;
  std::vector<msk::io::PvdEntry> entries;
  for (int i = 0; i < 5; ++i) entries.push_back({i / 60.0, "frames/frame_" + std::to_string(i) + ".vtp", i % 2});
  entries.push_back({1e-9, "a&b \"quoted\".vtp"});
  msk::io::write_pvd(tmp / "series.pvd", entries);
  EXPECT_EQ(msk::io::read_pvd(tmp / "series.pvd"), entries);
  EXPECT_NE(read_text(tmp / "series.pvd").find("type=\"Collection\""), std::string::npos);
  EXPECT_THROW(msk::io::write_pvd(tmp / "bad.pvd", {{std::nan(""), "x.vtp"}}), std::invalid_argument);
}

}  // namespace
