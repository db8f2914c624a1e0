// Malformed legacy VTK input, made in the test from a small valid file written by
// format_vtk_legacy: truncated, wrong counts, huge counts, NaN, out-of-range indices, wrong
// magic. Every one must throw ParseError naming the file and a line or byte position.
#include <io/vtk_legacy.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace msk::io {
namespace {

constexpr const char* kName = "corpus/tetra.vtk";

PolyData tetra() {
  PolyData d;
  d.mesh.vertices.resize(5, 3);
  d.mesh.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 5, 5, 5;  // point 4 unused
  d.mesh.triangles.resize(4, 3);
  d.mesh.triangles << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  d.point_data.push_back({"height", 1, {0, 0, 0, 1, 5}});
  d.cell_data.push_back({"region", 1, {1, 2, 3, 4}});
  return d;
}

std::string text_of(bool binary) {
  const auto b = format_vtk_legacy(tetra(), {.binary = binary});
  return std::string(reinterpret_cast<const char*>(b.data()), b.size());
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

/// Parses `s` expecting a ParseError; returns it (a default one naming "none" on failure).
ParseError parse_error(const std::string& s) {
  try {
    (void)parse_vtk_legacy(std::as_bytes(std::span(s.data(), s.size())), kName);
  } catch (const ParseError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(std::string(kName) + ":", 0), 0u) << what;
    EXPECT_TRUE(what.find(":line ") != std::string::npos || what.find(":byte ") != std::string::npos) << what;
    EXPECT_EQ(e.file(), kName);
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a ParseError: " << e.what();
    return ParseError("none", Position::line, 0, "wrong exception");
  }
  ADD_FAILURE() << "parsed without error";
  return ParseError("none", Position::line, 0, "no exception");
}

void expect_line(const std::string& s, uint64_t line, const std::string& words) {
  const ParseError e = parse_error(s);
  EXPECT_EQ(e.kind(), Position::line) << e.what();
  EXPECT_EQ(e.where(), line) << e.what();
  EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
}

void expect_byte(const std::string& s, uint64_t byte, const std::string& words) {
  const ParseError e = parse_error(s);
  EXPECT_EQ(e.kind(), Position::byte_offset) << e.what();
  EXPECT_EQ(e.where(), byte) << e.what();
  EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
}

TEST(VtkLegacyMalformed, BaseFilesAreValid) {
  for (const bool binary : {true, false}) {
    const std::string s = text_of(binary);
    EXPECT_NO_THROW((void)parse_vtk_legacy(std::as_bytes(std::span(s.data(), s.size())), kName));
  }
}

TEST(VtkLegacyMalformed, WrongMagic) {
  expect_line("", 1, "not a legacy VTK file");
  expect_line(replaced(text_of(false), "DataFile", "Datafile"), 1, "not a legacy VTK file");
  expect_line("\x89PNG\r\n\x1a\n", 1, "not a legacy VTK file");
  expect_line("# vtk DataFile Version 3.0", 1, "title line is missing");
  expect_line(replaced(text_of(false), "ASCII", "ASCI"), 3, "expected ASCII or BINARY");
  expect_line(replaced(text_of(false), "POLYDATA", "UNSTRUCTURED_GRID"), 4, "unsupported dataset type");
  expect_byte(replaced(text_of(true), "POLYDATA", "STRUCTURED_POINTS"), 46, "unsupported dataset type");
}

TEST(VtkLegacyMalformed, EveryTruncationFailsCleanly) {
  for (const bool binary : {true, false}) {
    const std::string s = text_of(binary);
    size_t failures = 0;
    for (size_t n = 0; n < s.size(); ++n) {
      const std::string cut = s.substr(0, n);
      try {
        // A cut right after a complete section (or in a trailing newline) is a valid file.
        const PolyData d = parse_vtk_legacy(std::as_bytes(std::span(cut.data(), cut.size())), kName);
        EXPECT_LE(d.mesh.triangle_count(), 4);
      } catch (const ParseError& e) {
        ++failures;
        const auto lines = static_cast<uint64_t>(std::count(cut.begin(), cut.end(), '\n')) + 1;
        EXPECT_LE(e.where(), e.kind() == Position::byte_offset ? n : lines) << e.what();
        EXPECT_EQ(e.file(), kName);
      }
    }
    EXPECT_GT(failures, s.size() * 3 / 4) << (binary ? "binary" : "ascii");
  }
}

TEST(VtkLegacyMalformed, TruncatedBinaryPointsNameTheOffset) {
  const std::string s = text_of(true);
  const size_t points = s.find("POINTS 5 double\n") + 16;
  expect_byte(s.substr(0, points + 8 * 7 + 3), points, "POINTS: 15 values announced but only 59 bytes are left");
  expect_byte(s.substr(0, points + 100), points, "POINTS: 15 values announced but only 100 bytes are left");
  const size_t polygons = s.find("POLYGONS 4 16\n") + 14;
  expect_byte(s.substr(0, polygons + 63), polygons, "POLYGONS: 16 values announced but only 63 bytes are left");
}

TEST(VtkLegacyMalformed, WrongCounts) {
  const std::string ascii = text_of(false);
  expect_line(replaced(ascii, "POINTS 5", "POINTS 6"), 11, "expected a number, found 'POLYGONS'");
  expect_line(replaced(ascii, "POINTS 5", "POINTS 4"), 10, "unknown or misplaced keyword '5'");
  expect_line(replaced(ascii, "POLYGONS 4 16", "POLYGONS 4 15"), 15, "cell 3 has 3 points");
  expect_line(replaced(ascii, "POLYGONS 4 16", "POLYGONS 4 17"), 15, "the list size is 17 but the 4 cells use 16");
  expect_line(replaced(ascii, "POLYGONS 4 16", "POLYGONS 5 16"), 15, "starts past the announced list size");
  expect_line(replaced(ascii, "POLYGONS 4 16", "POLYGONS 3 16"), 14, "the list size is 16 but the 3 cells use 12");
  expect_line(replaced(ascii, "POINT_DATA 5", "POINT_DATA 4"), 16, "POINT_DATA 4 does not match the 5 points");
  expect_line(replaced(ascii, "CELL_DATA 4", "CELL_DATA 5"), 24, "CELL_DATA 5 does not match the 4 cells");
  expect_line(replaced(ascii, "height 1 5", "height 1 6"), 18, "has 6 tuples, expected 5");
  expect_line(replaced(ascii, "3 1 2 3", "-3 1 2 3"), 15, "cell 3 has -3 points");
  const std::string binary = text_of(true);
  const size_t polygons = binary.find("POLYGONS 4 16\n");
  expect_byte(replaced(binary, "POLYGONS 4 16", "POLYGONS 4 15"), polygons + 14 + 12 * 4, "cell 3 has 3 points");
  EXPECT_EQ(parse_error(replaced(binary, "POINTS 5", "POINTS 6")).kind(), Position::byte_offset);
}

TEST(VtkLegacyMalformed, HugeCounts) {
  const std::string ascii = text_of(false);
  const std::string binary = text_of(true);
  expect_line(replaced(ascii, "POINTS 5", "POINTS 4000000000"), 5, "more than 32-bit indices can address");
  expect_line(replaced(ascii, "POINTS 5", "POINTS 99999999999999999999999"), 5, "non-negative integer");
  expect_line(replaced(ascii, "POINTS 5", "POINTS 200000000"), 5, "600000000 values announced");
  expect_byte(replaced(binary, "POINTS 5", "POINTS 2000000000"), binary.find("POINTS") + 25, "values announced");
  expect_line(replaced(ascii, "POLYGONS 4 16", "POLYGONS 4 4611686018427387904"), 11, "values announced");
  expect_line(replaced(ascii, "POLYGONS 4 16", "POLYGONS 4611686018427387904 4611686018427387904"), 11,
              "values announced");
  expect_byte(replaced(binary, "POLYGONS 4 16", "POLYGONS 4 1000000000"), binary.find("POLYGONS 4 16") + 22,
              "values announced");
  expect_line(replaced(ascii, "FieldData 1\nheight 1 5", "FieldData 1000000000000\nheight 1 5"), 17,
              "arrays cannot fit");
  expect_line(replaced(ascii, "height 1 5", "height 1000000000000000 5"), 18, "components is out of range");
  expect_line(replaced(ascii, "height 1 5", "height 1 1000000000000000"), 18, "has 1000000000000000 tuples");
  // Dataset-level field data (no tuple count to match) on lines 5-6.
  const auto field = [&](const std::string& array) {
    return replaced(ascii, "POINTS 5 double", "FIELD FieldData 1\n" + array + "\nPOINTS 5 double");
  };
  expect_line(field("big 2 1000000000000 double"), 6, "2000000000000 values announced");
  expect_line(field("big 65536 18446744073709551615 double"), 6, "overflow");
}

TEST(VtkLegacyMalformed, NaNAndInfinityCoordinates) {
  const std::string ascii = text_of(false);
  expect_line(replaced(ascii, "\n0 0 1\n", "\n0 nan 1\n"), 9, "point 3 coordinate 1 is NaN");
  expect_line(replaced(ascii, "\n0 0 1\n", "\n0 0 -inf\n"), 9, "point 3 coordinate 2 is infinite");
  expect_line(replaced(ascii, "\n0 0 1\n", "\n0 0 1e999\n"), 9, "out of range");
  std::string binary = text_of(true);
  const size_t points = binary.find("POINTS 5 double\n") + 16;
  const size_t value = points + (2 * 3 + 1) * 8;  // point 2, coordinate 1
  std::memcpy(binary.data() + value, "\x7f\xf8\0\0\0\0\0\0", 8);
  expect_byte(binary, value, "point 2 coordinate 1 is NaN");
  std::memcpy(binary.data() + value, "\xff\xf0\0\0\0\0\0\0", 8);
  expect_byte(binary, value, "point 2 coordinate 1 is infinite");
}

TEST(VtkLegacyMalformed, OutOfRangeIndices) {
  const std::string ascii = text_of(false);
  expect_line(replaced(ascii, "3 0 3 2", "3 0 5 2"), 14, "POLYGONS cell 2 refers to point 5 of 5");
  expect_line(replaced(ascii, "3 0 3 2", "3 0 -1 2"), 14, "refers to point -1");
  std::string binary = text_of(true);
  const size_t value = binary.find("POLYGONS 4 16\n") + 14 + (2 * 4 + 2) * 4;  // cell 2, second index
  std::memcpy(binary.data() + value, "\0\0\0\x05", 4);
  expect_byte(binary, value, "cell 2 refers to point 5 of 5");
  std::memcpy(binary.data() + value, "\xff\xff\xff\xff", 4);
  expect_byte(binary, value, "refers to point -1");
  std::memcpy(binary.data() + value, "\x7f\xff\xff\xff", 4);
  expect_byte(binary, value, "refers to point 2147483647");
}

TEST(VtkLegacyMalformed, BadKeywordsAndTypes) {
  const std::string ascii = text_of(false);
  expect_line(replaced(ascii, "POINTS 5 double", "POINTS 5 quaternion"), 5, "unsupported POINTS data type");
  expect_line(replaced(ascii, "height 1 5 double", "height 1 5 string"), 18, "unsupported FIELD array data type");
  expect_line(replaced(ascii, "POLYGONS", "POLYGONZ"), 11, "unknown or misplaced keyword 'POLYGONZ'");
  expect_line(replaced(ascii, "POLYGONS", "POINTS 0 float\nPOLYGONS"), 11, "a second POINTS section");
  expect_line(replaced(ascii, "POINTS 5 double", "VERTICES 0 0\nPOINTS 5 double"), 5, "VERTICES before POINTS");
  expect_line(replaced(ascii, "CELL_DATA 4", "POLYGONS 0 0\nCELL_DATA 4"), 24, "a second POLYGONS section");
  expect_line(replaced(ascii, "FIELD FieldData 1\nheight", "SCALARS s float 7\nheight"), 17, "1 to 4 components");
  std::string binary = text_of(true);
  expect_byte(replaced(binary, "POINTS 5 double\n", "POINTS 5 double junk\n"), binary.find("POINTS") + 16,
              "unexpected text before binary data");
  // Fuzzer find: a vertical tab and nothing after it left no token to quote (an empty optional).
  const std::string vt = "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET POLYDATA\nPOINTS 6 double\t\t\v\t";
  expect_byte(vt, vt.find('\v'), "unexpected whitespace before binary data");
}

TEST(VtkLegacyMalformed, Version5Offsets) {
  const std::string head =
      "# vtk DataFile Version 5.1\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n";
  expect_line(head + "POLYGONS 2 3\nOFFSETS vtktypeint64\n1 3\n", 9, "offset 0 = 1 is not in order");
  expect_line(head + "POLYGONS 3 3\nOFFSETS vtktypeint64\n0 3 2\n", 9, "offset 2 = 2 is not in order");
  expect_line(head + "POLYGONS 2 4\nOFFSETS vtktypeint64\n0 3\n", 9, "the offsets end at 3");
  expect_line(head + "POLYGONS 2 3\nOFFSETS float\n0 3\n", 8, "must have an integer type");
  expect_line(head + "POLYGONS 2 3\nCONNECTIVITY vtktypeint64\n0 3\n", 8, "expected OFFSETS");
  expect_line(head + "POLYGONS 2 3\nOFFSETS vtktypeint64\n0 3\nCONNECTIVITY vtktypeint64\n0 1 3\n", 11,
              "refers to point 3 of 3");
}

TEST(VtkLegacyMalformed, RandomByteFlipsNeverCrash) {
  std::mt19937 random(11);
  for (const bool binary : {true, false}) {
    const std::string s = text_of(binary);
    for (int trial = 0; trial < 3000; ++trial) {
      std::string m = s;
      const int flips = 1 + trial % 4;
      for (int f = 0; f < flips; ++f) m[random() % m.size()] = static_cast<char>(random() % 256);
      try {
        (void)parse_vtk_legacy(std::as_bytes(std::span(m.data(), m.size())), kName);
      } catch (const ParseError&) {
      }
    }
  }
}

}  // namespace
}  // namespace msk::io
