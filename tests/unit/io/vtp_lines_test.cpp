// VTP polylines: write→read round trips in every encoding, the Lines of every layout of the
// synthetic corpus (an independent writer), and the writer's refusals.
#include <io/vtp.hpp>

#include "mesh_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace {

using msk::io::DataArray;
using msk::io::PolyLines;
using msk::io::VtpEncoding;
using msk::io::VtpWriteOptions;

// `n` helices of `m` points each, plus a line of one point, an empty line and a line that
// revisits points of the first helix; point and cell data.
PolyLines helices(int n, int m) {
  PolyLines d;
  d.points.resize(n * m, 3);
  DataArray fibre{"fibre", 1, {}}, tangent{"tangent", 3, {}}, length{"length_m", 1, {}}, id{"id", 2, {}};
  for (int f = 0; f < n; ++f) {
    std::vector<int64_t> line;
    for (int k = 0; k < m; ++k) {
      const double t = 2 * std::numbers::pi * k / m;
      d.points.row(f * m + k) << 0.01 * f + 0.02 * std::cos(t), 0.02 * std::sin(t), 0.1 * k / m;
      line.push_back(f * m + k);
      fibre.values.push_back(f);
      for (const double c : {-std::sin(t), std::cos(t), 1e-300 * k}) tangent.values.push_back(c);
    }
    d.lines.push_back(line);
  }
  d.lines.push_back({int64_t{n * m - 1}});
  d.lines.push_back({});
  d.lines.push_back({2, 1, 0, 1});
  for (std::size_t l = 0; l < d.lines.size(); ++l) {
    length.values.push_back(0.1 + 1e-3 * static_cast<double>(l));
    id.values.push_back(static_cast<double>(l));
    id.values.push_back(-static_cast<double>(l) / 3.0);
  }
  d.point_data = {fibre, tangent};
  d.cell_data = {length, id};
  return d;
}

void expect_identical(const PolyLines& a, const PolyLines& b) {
  ASSERT_EQ(a.points.rows(), b.points.rows());
  EXPECT_TRUE(a.points == b.points);
  EXPECT_EQ(a.lines, b.lines);
  EXPECT_EQ(a.point_data, b.point_data);
  EXPECT_EQ(a.cell_data, b.cell_data);
}

TEST(VtpLinesRoundTrip, EveryEncodingHeaderAndCompressionIsExact) {
  const PolyLines d = helices(12, 21);
  for (const auto enc : {VtpEncoding::appended_raw, VtpEncoding::appended_base64, VtpEncoding::inline_base64})
    for (const bool compress : {false, true})
      for (const bool h64 : {false, true}) {
        SCOPED_TRACE(std::to_string(static_cast<int>(enc)) + (compress ? " zlib" : " raw") +
                     (h64 ? " UInt64" : " UInt32"));
        const VtpWriteOptions o{.compress = compress, .block_size = 500, .encoding = enc, .header_uint64 = h64};
        expect_identical(msk::io::parse_vtp_lines(msk::io::encode_vtp_lines(d, o), "mem.vtp"), d);
      }
}

TEST(VtpLinesRoundTrip, FilesRawAndZlib) {
  mesh_test::TempDir tmp;
  const PolyLines d = helices(100, 21);
  for (const bool compress : {false, true}) {
    const auto path = tmp / (compress ? "zlib.vtp" : "raw.vtp");
    msk::io::write_vtp_lines(path, d, {.compress = compress});
    expect_identical(msk::io::read_vtp_lines(path), d);
  }
  EXPECT_LT(std::filesystem::file_size(tmp / "zlib.vtp"), std::filesystem::file_size(tmp / "raw.vtp"));
  const std::string text = mesh_test::read_text(tmp / "raw.vtp");
  EXPECT_NE(text.find("NumberOfLines=\"103\""), std::string::npos);
  EXPECT_NE(text.find("NumberOfPolys=\"0\""), std::string::npos);
}

TEST(VtpLinesRoundTrip, Float32AndLengthUnit) {
  const PolyLines d = helices(3, 7);
  const PolyLines f = msk::io::parse_vtp_lines(
      msk::io::encode_vtp_lines(d, {.point_precision = msk::io::PointPrecision::float32}), "f.vtp");
  for (Eigen::Index i = 0; i < d.points.size(); ++i)
    EXPECT_EQ(f.points.data()[i], static_cast<double>(static_cast<float>(d.points.data()[i])));
  const auto mm = msk::io::encode_vtp_lines(d, {.length_unit_m = 0.001});
  EXPECT_NEAR(msk::io::parse_vtp_lines(mm, "mm.vtp").points(4, 0), d.points(4, 0) * 1000, 1e-12);
  EXPECT_TRUE(msk::io::parse_vtp_lines(mm, "mm.vtp", {.length_unit_m = 0.001}).points.isApprox(d.points, 1e-15));
  EXPECT_THROW(msk::io::parse_vtp_lines(mm, "mm.vtp", {.length_unit_m = -1}), std::invalid_argument);
}

TEST(VtpLinesRoundTrip, EmptyAndTheTriangleReaderSeesNoTriangles) {
  for (const bool compress : {false, true}) {
    const PolyLines r = msk::io::parse_vtp_lines(msk::io::encode_vtp_lines(PolyLines{}, {.compress = compress}), "e");
    EXPECT_EQ(r.points.rows(), 0);
    EXPECT_TRUE(r.lines.empty());
  }
  const PolyLines d = helices(2, 5);
  const msk::io::PolyData mesh = msk::io::parse_vtp(msk::io::encode_vtp_lines(d), "lines.vtp");
  EXPECT_TRUE(mesh.mesh.vertices == d.points);
  EXPECT_EQ(mesh.mesh.triangle_count(), 0);
  EXPECT_EQ(mesh.point_data, d.point_data);
}

// --- The synthetic corpus (corpus/vtp/make_vtp_corpus.py): one line [0 1], cell 11 ---

TEST(VtpLinesCorpus, EveryLayoutGivesTheLineAndItsCellData) {
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(mesh_test::corpus("vtp"))) {
    if (e.path().extension() != ".vtp") continue;
    SCOPED_TRACE(e.path().filename().string());
    ++files;
    const int copies = e.path().filename() == "shape_two_pieces.vtp" ? 2 : 1;
    const PolyLines d = msk::io::read_vtp_lines(e.path());
    ASSERT_EQ(d.points.rows(), 9 * copies);
    EXPECT_EQ(d.points.row(8), Eigen::RowVector3d(0.5, 0.5, 2).eval());
    ASSERT_EQ(d.lines.size(), static_cast<std::size_t>(copies));
    for (int c = 0; c < copies; ++c) EXPECT_EQ(d.lines[c], (std::vector<int64_t>{9 * c, 9 * c + 1}));
    ASSERT_EQ(d.point_data.size(), 2U);
    EXPECT_EQ(d.point_data[1].values.size(), 27U * copies);
    ASSERT_EQ(d.cell_data.size(), 1U);
    EXPECT_EQ(d.cell_data[0].name, "cellid");
    EXPECT_EQ(d.cell_data[0].values, std::vector<double>(copies, 11.0));
  }
  EXPECT_EQ(files, 8);
}

// --- The writer's refusals ---

TEST(VtpLinesWrite, RejectsInconsistentDataAndReportsUnwritablePaths) {
  PolyLines d = helices(3, 4);
  d.lines[1][2] = 12;
  EXPECT_THROW(msk::io::encode_vtp_lines(d), std::invalid_argument);
  d.lines[1][2] = -1;
  EXPECT_THROW(msk::io::encode_vtp_lines(d), std::invalid_argument);
  d = helices(3, 4);
  d.points(5, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(msk::io::encode_vtp_lines(d), std::invalid_argument);
  d = helices(3, 4);
  d.cell_data[0].values.pop_back();
  EXPECT_THROW(msk::io::encode_vtp_lines(d), std::invalid_argument);
  d = helices(3, 4);
  d.point_data[1].name = "fibre";
  EXPECT_THROW(msk::io::encode_vtp_lines(d), std::invalid_argument);
  EXPECT_THROW(msk::io::encode_vtp_lines(helices(3, 4), {.zlib_level = 11}), std::invalid_argument);
  mesh_test::TempDir tmp;
  EXPECT_THROW(msk::io::write_vtp_lines(tmp / "bad.vtp", d), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(tmp / "bad.vtp")) << "refused before the file is created";
  try {
    msk::io::write_vtp_lines("/nonexistent-dir/x.vtp", helices(2, 2));
    FAIL() << "no IoError";
  } catch (const msk::io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.vtp"), std::string::npos);
  }
}

}  // namespace
