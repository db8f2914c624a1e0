// Malformed VTP input, generated from valid files: every case must end in a ParseError that
// names the file and a line or byte offset, and random damage must never crash.
#include <io/vtp.hpp>

#include "mesh_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace {

using mesh_test::rejects;
using mesh_test::replace_once;

const auto parse = [](std::span<const std::byte> b, const std::string& name) { return msk::io::parse_vtp(b, name); };

// A small closed mesh (octahedron) with one point and one cell array.
msk::io::PolyData octahedron() {
  msk::io::PolyData d;
  d.mesh.vertices.resize(6, 3);
  d.mesh.vertices << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  d.mesh.triangles.resize(8, 3);
  d.mesh.triangles << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  d.point_data = {{"p", 1, {0, 1, 2, 3, 4, 5}}};
  d.cell_data = {{"c", 2, std::vector<double>(16, 0.25)}};
  return d;
}

std::string encoded(const msk::io::VtpWriteOptions& o) {
  return mesh_test::as_string(msk::io::encode_vtp(octahedron(), o));
}

// Offset of the first appended byte (after the '_' marker).
std::size_t appended(const std::string& f) { return f.find('_', f.find("<AppendedData")) + 1; }

std::string ascii() { return mesh_test::read_text(mesh_test::corpus("vtp/shape_ascii.vtp")); }

TEST(VtpMalformed, TruncatedAnywhere) {
  const std::vector<std::string> files = {ascii(), encoded({}), encoded({.compress = true}),
                                          encoded({.encoding = msk::io::VtpEncoding::appended_base64}),
                                          encoded({.compress = true, .encoding = msk::io::VtpEncoding::inline_base64})};
  for (const std::string& f : files)
    for (std::size_t cut = 0; cut < f.size() - 1; cut += 1 + f.size() / 40)
      EXPECT_TRUE(rejects(parse, f.substr(0, cut), "cut.vtp")) << "cut at " << cut;
}

TEST(VtpMalformed, WrongAndHugeCounts) {
  const std::string a = ascii();
  for (const char* points : {"10", "8", "0", "2000000000", "4000000000", "99999999999999999999", "-1", "x"})
    EXPECT_TRUE(rejects(
        parse, replace_once(a, "NumberOfPoints=\"9\"", std::string("NumberOfPoints=\"") + points + "\""), "n.vtp"))
        << points;
  for (const char* polys : {"4", "2", "99999999999999"})
    EXPECT_TRUE(
        rejects(parse, replace_once(a, "NumberOfPolys=\"3\"", std::string("NumberOfPolys=\"") + polys + "\""), "n.vtp"))
        << polys;
  EXPECT_TRUE(
      rejects(parse, replace_once(a, "NumberOfVerts=\"1\"", "NumberOfVerts=\"2\""), "cells.vtp"));  // cell data count
  EXPECT_TRUE(rejects(parse,
                      replace_once(a, "NumberOfComponents=\"3\" format=\"ascii\">\n          0.0 0.0 0.0 1.0 -1.0",
                                   "NumberOfComponents=\"0\" format=\"ascii\">\n          0.0 0.0 0.0 1.0 -1.0"),
                      "c.vtp"));
  for (const bool compress : {false, true}) {
    const std::string b = encoded({.compress = compress});
    for (const char* points : {"7", "5", "2147483647", "4000000000"})
      EXPECT_TRUE(rejects(
          parse, replace_once(b, "NumberOfPoints=\"6\"", std::string("NumberOfPoints=\"") + points + "\""), "b.vtp"))
          << points;
    EXPECT_TRUE(rejects(parse, replace_once(b, "NumberOfPolys=\"8\"", "NumberOfPolys=\"9000000000000\""), "b.vtp"));
  }
}

TEST(VtpMalformed, NonFiniteCoordinates) {
  for (const char* bad : {"nan", "inf", "-inf", "1e999"})
    EXPECT_TRUE(rejects(parse, replace_once(ascii(), "0.5 0.5 2.0", std::string(bad) + " 0.5 2.0"), "nan.vtp")) << bad;
  // Binary NaN: the Float64 x of point 0 (raw appended: after the point and cell arrays).
  std::string b = encoded({});
  const std::size_t points = appended(b) + (8 + 6 * 8) + (8 + 16 * 8) + 8;
  const double nan = std::nan("");
  std::memcpy(b.data() + points, &nan, 8);
  EXPECT_TRUE(rejects(parse, b, "nanb.vtp"));
}

TEST(VtpMalformed, OutOfRangeIndicesAndOffsets) {
  const std::string a = ascii();
  EXPECT_TRUE(rejects(parse, replace_once(a, "0 3 2 1 4 5 6 7 8 0 1 5", "0 3 2 1 4 5 6 7 9 0 1 5"), "idx.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "0 3 2 1 4 5 6 7 8 0 1 5", "0 3 2 -1 4 5 6 7 8 0 1 5"), "idx.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "1 2 5 6 7", "1 2 5 6 70"), "strip.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "4 9 12", "4 3 12"), "offs.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "4 9 12", "4 9 13"), "offs.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "4 9 12", "4 9 99999999999"), "offs.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "4 9 12", "4 9 1.5"), "offs.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "4 9 12", "4 9 12 15"), "extra.vtp"));
  std::string b = encoded({});
  const std::size_t conn = appended(b) + (8 + 6 * 8) + (8 + 16 * 8) + (8 + 18 * 8) + 8;
  const int32_t bad = 6;
  std::memcpy(b.data() + conn + 4, &bad, 4);
  EXPECT_TRUE(rejects(parse, b, "idxb.vtp"));
  try {
    parse(mesh_test::as_bytes(b), "idxb.vtp");
  } catch (const msk::io::ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("refers to point 6 of 6"), std::string::npos) << e.what();
  }
}

TEST(VtpMalformed, BadXmlAndWrongMagic) {
  const std::string a = ascii();
  EXPECT_TRUE(rejects(parse, "", "empty.vtp"));
  EXPECT_TRUE(rejects(parse, std::string("\x89PNG\r\n\x1a\n\0\0\0", 11), "png.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "</Piece>", ""), "xml.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "<Points>", "<Points"), "xml.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "type=\"PolyData\"", "type=\"UnstructuredGrid\""), "magic.vtp"));
  EXPECT_TRUE(
      rejects(parse, replace_once(replace_once(a, "<VTKFile", "<VTKFilx"), "</VTKFile>", "</VTKFilx>"), "magic.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "<PolyData>", "<PolyDatx>"), "magic.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "byte_order=\"LittleEndian\"", "byte_order=\"Middle\""), "order.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "version=\"0.1\"", "header_type=\"UInt16\""), "hdr.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(a, "type=\"Float32\" Name=\"Points\"", "type=\"Float16\" Name=\"Points\""),
                      "type.vtp"));
  EXPECT_TRUE(rejects(parse,
                      replace_once(a, "Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\"",
                                   "Name=\"Points\" NumberOfComponents=\"3\" format=\"hex\""),
                      "fmt.vtp"));
  const std::size_t polys = a.find("<Polys>");
  EXPECT_TRUE(rejects(
      parse, a.substr(0, polys) + replace_once(a.substr(polys), "Name=\"connectivity\"", "Name=\"connectivitx\""),
      "conn.vtp"));
  const std::string b = encoded({});
  EXPECT_TRUE(rejects(parse, replace_once(b, "encoding=\"raw\"", "encoding=\"rot13\""), "enc.vtp"));
  EXPECT_TRUE(
      rejects(parse, replace_once(b, "byte_order", "compressor=\"vtkLZ4DataCompressor\" byte_order"), "lz4.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(b, "offset=\"0\"", "offset=\"99999\""), "off.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(b, "   _", "   x_"), "marker.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(b, "</AppendedData>", "</AppendedDatx>"), "close.vtp"));
  EXPECT_TRUE(rejects(parse, replace_once(b, "format=\"appended\"", "format=\"ascii\""), "fmt.vtp"));
}

TEST(VtpMalformed, BadBase64) {
  for (const auto enc : {msk::io::VtpEncoding::inline_base64, msk::io::VtpEncoding::appended_base64}) {
    const std::string b = encoded({.encoding = enc});
    const std::size_t data =
        enc == msk::io::VtpEncoding::inline_base64 ? b.find("format=\"binary\">") + 20 : appended(b) + 4;
    for (const char bad : {'*', '=', '-', '\x01', '\xc3'}) {
      std::string m = b;
      m[data] = bad;
      EXPECT_TRUE(rejects(parse, m, "b64.vtp")) << int(bad);
    }
  }
}

TEST(VtpMalformed, BadZlib) {
  const std::string b = encoded({.compress = true});
  const std::size_t header = appended(b);  // first array: 4 words of 8 bytes, then its stream
  for (std::size_t k = 0; k < 12; ++k) {
    std::string m = b;
    m[header + 32 + 2 + k] = static_cast<char>(m[header + 32 + 2 + k] ^ 0x5a);
    EXPECT_TRUE(rejects(parse, m, "z.vtp")) << "byte " << k;
  }
  const auto set_word = [&](std::size_t word, uint64_t value) {
    std::string m = b;
    std::memcpy(m.data() + header + 8 * word, &value, 8);
    return m;
  };
  for (const uint64_t v : {uint64_t{0}, uint64_t{2}, uint64_t{1} << 40, ~uint64_t{0}})
    EXPECT_TRUE(rejects(parse, set_word(0, v), "nblocks.vtp")) << v;  // block count
  for (const uint64_t v : {uint64_t{1}, uint64_t{47}}) EXPECT_TRUE(rejects(parse, set_word(1, v), "usize.vtp")) << v;
  for (const uint64_t v : {uint64_t{1}, uint64_t{47}, uint64_t{1} << 40})
    EXPECT_TRUE(rejects(parse, set_word(2, v), "psize.vtp")) << v;  // last block size
  for (const uint64_t v : {uint64_t{1}, uint64_t{100000}, ~uint64_t{0}})
    EXPECT_TRUE(rejects(parse, set_word(3, v), "csize.vtp")) << v;  // compressed size
}

TEST(VtpMalformed, RawHeaderSizeMismatch) {
  const std::string b = encoded({.header_uint64 = false});
  const std::size_t header = appended(b);
  for (const uint32_t v : {0U, 47U, 49U, 0xffffffffU}) {
    std::string m = b;
    std::memcpy(m.data() + header, &v, 4);
    EXPECT_TRUE(rejects(parse, m, "hdr.vtp")) << v;
  }
}

TEST(VtpMalformed, CellDataRepeatedPastAnyPlausibleSizeIsRefused) {
  // corpus/vtp/make_vtp_corpus.py: 11 KB whose one 4096-component cell tuple, repeated for the
  // ~2M triangles of its fan, would take 64 GB.
  const std::string bomb = mesh_test::read_text(mesh_test::corpus("vtp_malformed/celldata_bomb.vtp"));
  ASSERT_FALSE(bomb.empty());
  EXPECT_TRUE(rejects(parse, bomb, "bomb.vtp"));
}

TEST(VtpMalformed, RandomDamageNeverCrashes) {
  std::vector<std::string> files = {ascii(),
                                    encoded({}),
                                    encoded({.compress = true, .block_size = 64}),
                                    encoded({.encoding = msk::io::VtpEncoding::appended_base64}),
                                    encoded({.compress = true, .encoding = msk::io::VtpEncoding::inline_base64}),
                                    encoded({.header_uint64 = false})};
  for (const char* c :
       {"vtp/shape_appended_raw_u64_zlib_be.vtp", "vtp/shape_appended_base64_zlib.vtp", "vtp/shape_two_pieces.vtp"})
    files.push_back(mesh_test::read_text(mesh_test::corpus(c)));
  std::mt19937 rng(2392);
  for (const std::string& f : files)
    for (int i = 0; i < 400; ++i) {
      const std::string m = mesh_test::mutate(f, rng);
      ASSERT_TRUE(mesh_test::survives(parse, m, "rand.vtp")) << "mutation " << i;
    }
}

}  // namespace
