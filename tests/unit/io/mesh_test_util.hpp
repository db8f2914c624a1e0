#pragma once
// Helpers shared by the mesh-format tests: data and corpus locations, byte buffers, a
// temporary folder, and checks that a parser rejects input with a positioned ParseError.
#include <io/error.hpp>
#include <io/poly_data.hpp>

#include <gtest/gtest.h>

#include "support/temp_dir.hpp"

#include <array>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <vector>

namespace mesh_test {

/// $MSK_DATA_ROOT (set by ctest), empty when unset.
inline std::filesystem::path data_root() {
  const char* root = std::getenv("MSK_DATA_ROOT");
  return root == nullptr ? std::filesystem::path() : std::filesystem::path(root);
}

/// A file of this test's corpus (tests/unit/io/corpus).
inline std::filesystem::path corpus(const std::string& relative) {
  return std::filesystem::path(MSK_TEST_CORPUS_DIR) / relative;
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::span<const std::byte> as_bytes(const std::string& s) {
  return std::as_bytes(std::span(s.data(), s.size()));
}

inline std::string as_string(std::span<const std::byte> b) {
  return {reinterpret_cast<const char*>(b.data()), b.size()};
}

/// Replaces the first occurrence of `from` (which must occur) by `to`.
inline std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not found";
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

using TempDir = msk::test_data::TempDir;

/// Whether `what` reads "<name>:line N: …" or "<name>:byte N: …".
inline bool names_position(const std::string& what, const std::string& name) {
  for (const char* kind : {":line ", ":byte "}) {
    const std::string prefix = name + kind;
    if (what.rfind(prefix, 0) != 0) continue;
    std::size_t i = prefix.size();
    const std::size_t digits = i;
    while (i < what.size() && what[i] >= '0' && what[i] <= '9') ++i;
    return i > digits && what.compare(i, 2, ": ") == 0;
  }
  return false;
}

/// parse(bytes, name) must throw a ParseError naming `name` and a line or byte position.
template <class Parse>
::testing::AssertionResult rejects(Parse&& parse, const std::string& bytes, const std::string& name) {
  try {
    parse(as_bytes(bytes), name);
  } catch (const msk::io::ParseError& e) {
    if (names_position(e.what(), name)) return ::testing::AssertionSuccess() << e.what();
    return ::testing::AssertionFailure() << "ParseError without file and position: " << e.what();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "not a ParseError: " << e.what();
  }
  return ::testing::AssertionFailure() << name << " was accepted";
}

/// parse(bytes, name) must either succeed or throw a positioned ParseError.
template <class Parse>
::testing::AssertionResult survives(Parse&& parse, const std::string& bytes, const std::string& name) {
  try {
    parse(as_bytes(bytes), name);
  } catch (const msk::io::ParseError& e) {
    if (!names_position(e.what(), name))
      return ::testing::AssertionFailure() << "ParseError without file and position: " << e.what();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "not a ParseError: " << e.what();
  }
  return ::testing::AssertionSuccess();
}

/// Deterministic damage to a valid file: a flipped byte, a cut, a removed or repeated
/// chunk, or an inserted digit run (which turns counts huge).
inline std::string mutate(const std::string& s, std::mt19937& rng) {
  if (s.empty()) return s;
  std::uniform_int_distribution<std::size_t> pos(0, s.size() - 1);
  std::string m = s;
  switch (rng() % 5) {
    case 0:
      m[pos(rng)] = static_cast<char>(rng());
      break;
    case 1:
      m.resize(pos(rng));
      break;
    case 2: {
      const std::size_t at = pos(rng);
      m.erase(at, std::min<std::size_t>(1 + rng() % 64, m.size() - at));
      break;
    }
    case 3: {
      const std::size_t at = pos(rng);
      m.insert(at, s.substr(at, 1 + rng() % 64));
      break;
    }
    default:
      m.insert(pos(rng), "99999999999");
      break;
  }
  return m;
}

// --- The unit cube of the corpus files (corpus/mesh/cube.*): six quads, fan-triangulated ---

inline const std::vector<std::array<double, 3>>& cube_vertices() {
  static const std::vector<std::array<double, 3>> v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                                       {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  return v;
}

/// The quads [0 3 2 1] [4 5 6 7] [0 1 5 4] [1 2 6 5] [2 3 7 6] [3 0 4 7], each as (a b c) (a c d).
inline const std::vector<std::array<int, 3>>& cube_triangles() {
  static const std::vector<std::array<int, 3>> t = {{0, 3, 2}, {0, 2, 1}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                                                    {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  return t;
}

/// The mesh is the cube with the corpus's vertex numbering.
inline void expect_cube(const msk::io::PolyData& d) {
  ASSERT_EQ(d.mesh.vertex_count(), 8);
  ASSERT_EQ(d.mesh.triangle_count(), 12);
  for (int v = 0; v < 8; ++v)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(d.mesh.vertices(v, k), cube_vertices()[v][k]) << "vertex " << v;
  for (int t = 0; t < 12; ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(d.mesh.triangles(t, k), cube_triangles()[t][k]) << "triangle " << t;
}

/// The mesh has the cube's triangles corner by corner, whatever its vertex numbering.
inline void expect_cube_geometry(const msk::io::PolyData& d) {
  ASSERT_EQ(d.mesh.triangle_count(), 12);
  EXPECT_EQ(d.mesh.vertex_count(), 8);
  for (int t = 0; t < 12; ++t)
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(d.mesh.vertices(d.mesh.triangles(t, k), c), cube_vertices()[cube_triangles()[t][k]][c])
            << "triangle " << t << " corner " << k;
}

}  // namespace mesh_test
