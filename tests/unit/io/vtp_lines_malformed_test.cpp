// Malformed VTP polylines, generated from valid files: every case must end in a ParseError that
// names the file and a line or byte offset, and random damage must never crash.
#include <io/vtp.hpp>

#include "mesh_test_util.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace {

using mesh_test::rejects;
using mesh_test::replace_once;

const auto parse = [](std::span<const std::byte> b, const std::string& name) {
  return msk::io::parse_vtp_lines(b, name);
};

// Two polylines over five points (0-1-2 and 3-4) with one point and one cell array.
msk::io::PolyLines two_lines() {
  msk::io::PolyLines d;
  d.points.resize(5, 3);
  d.points << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0;
  d.lines = {{0, 1, 2}, {3, 4}};
  d.point_data = {{"p", 1, {0, 1, 2, 3, 4}}};
  d.cell_data = {{"c", 2, {0.5, 1.5, 2.5, 3.5}}};
  return d;
}

std::string encoded(const msk::io::VtpWriteOptions& o) {
  return mesh_test::as_string(msk::io::encode_vtp_lines(two_lines(), o));
}

// Offset of the first appended byte (after the '_' marker).
std::size_t appended(const std::string& f) { return f.find('_', f.find("<AppendedData")) + 1; }

std::string ascii() { return mesh_test::read_text(mesh_test::corpus("vtp/shape_ascii.vtp")); }

TEST(VtpLinesMalformed, TruncatedAnywhere) {
  const std::vector<std::string> files = {ascii(), encoded({}), encoded({.compress = true}),
                                          encoded({.encoding = msk::io::VtpEncoding::appended_base64}),
                                          encoded({.compress = true, .encoding = msk::io::VtpEncoding::inline_base64})};
  for (const std::string& f : files)
    for (std::size_t cut = 0; cut < f.size() - 1; cut += 1 + f.size() / 40)
      EXPECT_TRUE(rejects(parse, f.substr(0, cut), "cut.vtp")) << "cut at " << cut;
}

TEST(VtpLinesMalformed, WrongAndHugeCounts) {
  const std::string a = ascii();
  for (const char* lines : {"2", "0", "99999999999999", "-1", "x"})
    EXPECT_TRUE(
        rejects(parse, replace_once(a, "NumberOfLines=\"1\"", std::string("NumberOfLines=\"") + lines + "\""), "n.vtp"))
        << lines;
  for (const bool compress : {false, true}) {
    const std::string b = encoded({.compress = compress});
    for (const char* lines : {"3", "1", "4000000000", "9000000000000"})
      EXPECT_TRUE(rejects(parse, replace_once(b, "NumberOfLines=\"2\"", std::string("NumberOfLines=\"") + lines + "\""),
                          "b.vtp"))
          << lines;
    for (const char* points : {"4", "6", "2147483647"})
      EXPECT_TRUE(rejects(
          parse, replace_once(b, "NumberOfPoints=\"5\"", std::string("NumberOfPoints=\"") + points + "\""), "b.vtp"))
          << points;
  }
}

TEST(VtpLinesMalformed, OutOfRangeIndicesAndOffsets) {
  const std::string a = ascii();
  const std::size_t lines = a.find("<Lines>");
  const auto in_lines = [&](const std::string& from, const std::string& to) {
    return a.substr(0, lines) + replace_once(a.substr(lines), from, to);
  };
  EXPECT_TRUE(rejects(parse, in_lines("0 1\n", "0 9\n"), "idx.vtp"));
  EXPECT_TRUE(rejects(parse, in_lines("0 1\n", "-1 1\n"), "idx.vtp"));
  EXPECT_TRUE(rejects(parse, in_lines("0 1\n", "0 1.5\n"), "idx.vtp"));
  EXPECT_TRUE(rejects(parse, in_lines("            2\n", "            3\n"), "offs.vtp"));
  EXPECT_TRUE(rejects(parse, in_lines("            2\n", "            99999999999\n"), "offs.vtp"));
  EXPECT_TRUE(rejects(parse, in_lines("Name=\"offsets\"", "Name=\"offsetz\""), "names.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "<Lines>", "<Linez>"), "section.vtp"));
  // Raw appended: p, c, Points, then connectivity (Int32) whose second entry becomes 5.
  std::string b = encoded({});
  const std::size_t conn = appended(b) + (8 + 5 * 8) + (8 + 4 * 8) + (8 + 15 * 8) + 8;
  const int32_t bad = 5;
  std::memcpy(b.data() + conn + 4, &bad, 4);
  try {
    parse(mesh_test::as_bytes(b), "idxb.vtp");
    ADD_FAILURE() << "accepted";
  } catch (const msk::io::ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("refers to point 5 of 5"), std::string::npos) << e.what();
  }
  // Decreasing offsets: (3, 5) becomes (3, 2).
  std::string c = encoded({});
  const std::size_t offs = conn + 5 * 4 + 8;
  const int32_t two = 2;
  std::memcpy(c.data() + offs + 4, &two, 4);
  EXPECT_TRUE(rejects(parse, c, "offsb.vtp"));
}

TEST(VtpLinesMalformed, BadXmlCellDataAndNonFinitePoints) {
  const std::string a = ascii();
  EXPECT_TRUE(rejects(parse, "", "empty.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "</Piece>", ""), "xml.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "type=\"PolyData\"", "type=\"UnstructuredGrid\""), "magic.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "10 11 12 13 14 15", "10 11 12 13 14"), "cells.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "0.5 0.5 2.0", "nan 0.5 2.0"), "nan.vtp"));
  const std::string b = encoded({});
  EXPECT_TRUE(rejects(parse, replace_once(b, "offset=\"0\"", "offset=\"99999\""), "off.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(b, "format=\"appended\"", "format=\"ascii\""), "fmt.vtp"));
  EXPECT_TRUE(
      rejects(parse, replace_once(b, "byte_order", "compressor=\"vtkLZ4DataCompressor\" byte_order"), "lz4.vtp"));
}

TEST(VtpLinesMalformed, RandomDamageNeverCrashes) {
  std::vector<std::string> files = {ascii(),
                                    encoded({}),
                                    encoded({.compress = true, .block_size = 16}),
                                    encoded({.encoding = msk::io::VtpEncoding::appended_base64}),
                                    encoded({.compress = true, .encoding = msk::io::VtpEncoding::inline_base64}),
                                    encoded({.header_uint64 = false})};
  for (const char* c : {"vtp/shape_appended_raw_u64_zlib_be.vtp", "vtp/shape_two_pieces.vtp"})
    files.push_back(mesh_test::read_text(mesh_test::corpus(c)));
  std::mt19937 rng(7);
  for (const std::string& f : files)
    for (int i = 0; i < 400; ++i) {
      const std::string m = mesh_test::mutate(f, rng);
      ASSERT_TRUE(mesh_test::survives(parse, m, "rand.vtp")) << "mutation " << i;
    }
}

}  // namespace
