// PLY: the ascii corpus cube, binary cubes in both byte orders written here with assorted
// property types, and malformed input.
#include <io/ply.hpp>

#include "mesh_test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <random>

namespace {

using mesh_test::rejects;
using mesh_test::replace_once;

const auto parse = [](std::span<const std::byte> b, const std::string& name) { return msk::io::parse_ply(b, name); };

// Appends v in the given byte order.
template <class T>
void put(std::string& out, T v, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

// The cube as binary PLY: double x/y/z between float and uchar extras, a uint count with
// ushort indices or a uchar count with int indices, a trailing per-face list, an extra element.
std::string binary_cube(bool big, bool wide) {
  std::string h = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") + " 1.0\n";
  h +=
      "comment written by ply_test\nelement vertex 8\nproperty float confidence\nproperty double x\nproperty double y\n"
      "property double z\nproperty uchar red\n";
  h += wide ? "element face 6\nproperty list uint ushort vertex_indices\n"
            : "element face 6\nproperty list uchar int vertex_indices\n";
  h += "property list uchar float texcoord\nelement material 1\nproperty short id\nend_header\n";
  std::string d;
  for (const auto& v : mesh_test::cube_vertices()) {
    put(d, 0.5F, big);
    for (const double c : v) put(d, c, big);
    put(d, uint8_t{200}, big);
  }
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  for (const auto& q : quads) {
    if (wide)
      put(d, uint32_t{4}, big);
    else
      put(d, uint8_t{4}, big);
    for (const int i : q) {
      if (wide)
        put(d, static_cast<uint16_t>(i), big);
      else
        put(d, int32_t{i}, big);
    }
    put(d, uint8_t{2}, big);
    put(d, 0.25F, big);
    put(d, 0.75F, big);
  }
  put(d, int16_t{-3}, big);
  return h + d;
}

TEST(Ply, CorpusCubes) {
  for (const char* f :
       {"mesh/cube_ascii.ply", "mesh/cube_binary_little_endian.ply", "mesh/cube_binary_big_endian.ply"}) {
    SCOPED_TRACE(f);
    mesh_test::expect_cube(msk::io::read_ply(mesh_test::corpus(f)));
  }
}

TEST(Ply, BinaryCubesInBothByteOrders) {
  for (const bool big : {false, true})
    for (const bool wide : {false, true}) {
      SCOPED_TRACE(std::string(big ? "big" : "little") + (wide ? " uint/ushort" : " uchar/int"));
      mesh_test::expect_cube(parse(mesh_test::as_bytes(binary_cube(big, wide)), "b.ply"));
    }
  const std::string cube = binary_cube(false, false);
  const auto mm = msk::io::parse_ply(mesh_test::as_bytes(cube), "b.ply", {.length_unit_m = 0.001});
  EXPECT_DOUBLE_EQ(mm.mesh.vertices(6, 0), 0.001);
}

TEST(Ply, CrlfHeaderAndNoFaces) {
  const auto d = parse(
      mesh_test::as_bytes(std::string("ply\r\nformat ascii 1.0\r\nelement vertex 2\r\nproperty float x\r\n"
                                      "property float y\r\nproperty float z\r\nend_header\r\n0 0 0\r\n1 2 3\r\n")),
      "crlf.ply");
  EXPECT_EQ(d.mesh.vertex_count(), 2);
  EXPECT_EQ(d.mesh.vertices(1, 2), 3.0);
  EXPECT_EQ(d.mesh.triangle_count(), 0);
}

TEST(PlyMalformed, Header) {
  const std::string cube = mesh_test::read_text(mesh_test::corpus("mesh/cube_ascii.ply"));
  const std::vector<std::pair<std::string, std::string>> edits = {
      {"ply\n", "plx\n"},
      {"ply\n", ""},
      {"end_header\n", "end_headr\n"},
      {"end_header\n", ""},
      {"format ascii 1.0", "format ebcdic 1.0"},
      {"format ascii 1.0", "format ascii"},
      {"format ascii 1.0\n", ""},
      {"property float x", "property half x"},
      {"property float x", "property float w"},
      {"element vertex 8", "element vertex -8"},
      {"element vertex 8", "element vertex 99999999999"},
      {"element vertex 8", "element vertex 4294967296"},
      {"element vertex 8", "element vertex x"},
      {"element face 6", "element face 99999999999"},
      {"element face 6", "element face 7"},
      {"vertex_indices", "vertex_indexes"},
      {"list uchar int", "list float int"},
      {"list uchar int", "list uchar float"},
      {"list uchar int", "list uchar"},
      {"comment", "commentary"},
      {"obj_info synthetic", "obj_info synthetic\nproperty"},
      {"element vertex 8", "element vertex 8 extra"}};
  for (const auto& [from, to] : edits) {
    std::string m = cube;
    if (from == "ply\n")
      m = to + cube.substr(4);
    else
      m = replace_once(cube, from, to);
    EXPECT_TRUE(rejects(parse, m, "h.ply")) << from << " -> " << to;
  }
  EXPECT_TRUE(rejects(parse, replace_once(cube, "ply\nformat", "ply\nproperty float q\nformat"), "p.ply"));
  EXPECT_TRUE(rejects(parse, "ply\nformat ascii 1.0\nproperty float x\nend_header\n", "p.ply"));
}

TEST(PlyMalformed, AsciiData) {
  const std::string cube = mesh_test::read_text(mesh_test::corpus("mesh/cube_ascii.ply"));
  for (std::size_t cut = cube.find("end_header"); cut < cube.rfind("1 2\n"); cut += 3)
    EXPECT_TRUE(rejects(parse, cube.substr(0, cut), "cut.ply")) << cut;
  for (const char* face : {"4 0 3 2 8 7", "4 0 3 2 -1 7", "4 0 3 2 99999999999 7", "4 0 3 2 x 7", "255 0 3 2 1 7",
                           "-4 0 3 2 1 7", "4 0 3 2 1.5 7"})
    EXPECT_TRUE(rejects(parse, replace_once(cube, "4 0 3 2 1 7", face), "face.ply")) << face;
  for (const char* vertex :
       {"nan 1 0 0 0 -1 0 0 255", "1 inf 0 0 0 -1 0 0 255", "1 1 1e999 0 0 -1 0 0 255", "1 1 q 0 0 -1 0 0 255"})
    EXPECT_TRUE(rejects(parse, replace_once(cube, "1 1 0 0 0 -1 0 0 255", vertex), "vertex.ply")) << vertex;
  try {
    parse(mesh_test::as_bytes(replace_once(cube, "4 1 2 6 5 7", "4 1 2 6 9 7")), "line.ply");
    FAIL();
  } catch (const msk::io::ParseError& e) {
    EXPECT_EQ(e.where(), 33U) << e.what();  // the face's line
  }
}

TEST(PlyMalformed, BinaryData) {
  for (const bool big : {false, true}) {
    const std::string good = binary_cube(big, false);
    const std::size_t data = good.find("end_header\n") + 11;
    for (std::size_t cut = data; cut < good.size(); ++cut)
      EXPECT_TRUE(rejects(parse, good.substr(0, cut), "cut.ply")) << cut;
    std::string nan = good, bad;
    put(bad, std::nan(""), big);
    nan.replace(data + 4 + 8, 8, bad);  // y of vertex 0
    EXPECT_TRUE(rejects(parse, nan, "nan.ply"));
    std::string idx = good;
    idx[data + 8 * 29 + 1 + 3] = 9;  // low byte of face 0's first index (big endian) or high byte (little)
    EXPECT_TRUE(rejects(parse, idx, "idx.ply"));
    std::string count = good;
    count[data + 8 * 29] = static_cast<char>(255);  // face 0's vertex count
    EXPECT_TRUE(rejects(parse, count, "count.ply"));
  }
}

TEST(PlyMalformed, RandomDamageNeverCrashes) {
  std::mt19937 rng(3);
  const std::vector<std::string> files = {mesh_test::read_text(mesh_test::corpus("mesh/cube_ascii.ply")),
                                          binary_cube(false, true), binary_cube(true, false)};
  for (const auto& f : files)
    for (int i = 0; i < 1500; ++i) ASSERT_TRUE(mesh_test::survives(parse, mesh_test::mutate(f, rng), "r.ply")) << i;
}

}  // namespace
