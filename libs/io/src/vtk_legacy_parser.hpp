#pragma once
// The state of one legacy VTK PolyData parse, shared by vtk_legacy_read.cpp (geometry and
// cells) and vtk_legacy_attributes.cpp (POINT_DATA / CELL_DATA). Private.
#include <io/poly_data.hpp>
#include <io/vtk_legacy.hpp>

#include "vtk_legacy_cursor.hpp"

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace msk::io::vtk_detail {

/// The four cell sections, in VTK's cell-numbering order.
enum class CellSection { vertices = 0, lines = 1, polygons = 2, strips = 3 };

struct Parser {
  Parser(std::span<const std::byte> bytes, const std::string& name, const MeshReadOptions& options)
      : cursor(bytes, name), options(options) {}

  Cursor cursor;
  MeshReadOptions options;
  int version_major = 0;

  bool have_points = false;
  int64_t point_count = 0;
  geometry::VertexMatrix points;

  std::vector<std::array<int32_t, 3>> triangles;
  std::vector<uint32_t> triangle_cell;       // index of the source cell within its section
  std::vector<CellSection> triangle_section;  // the section it came from
  std::array<uint64_t, 4> cell_counts{};
  std::array<bool, 4> have_section{};

  enum class Attributes { none, point, cell } attributes = Attributes::none;
  bool seen_point_data = false, seen_cell_data = false;
  std::vector<DataArray> point_data;
  std::vector<DataArray> cell_data;  // per cell, expanded to triangles in finish()

  uint64_t total_cells() const noexcept { return cell_counts[0] + cell_counts[1] + cell_counts[2] + cell_counts[3]; }
};

/// Reads one dataset-attribute block whose keyword (already consumed, at byte `at`) is
/// `keyword`: SCALARS, VECTORS, ... or FIELD, into parser.point_data / cell_data. Returns false
/// if `keyword` is not an attribute keyword (nothing consumed).
bool read_attribute(Parser& parser, std::string_view keyword, size_t at);

/// Reads a FIELD block (name and array count already on the cursor) and returns its arrays,
/// each checked to have `tuples` tuples unless `tuples` is 0 (dataset-level field data).
std::vector<DataArray> read_field(Parser& parser, uint64_t tuples, bool check_tuples);

/// Skips a METADATA block (keyword consumed): lines up to and including the first blank one.
void skip_metadata(Cursor& cursor);

/// Decodes VTK's %XX escapes in an array name.
std::string decode_name(std::string_view name);

}  // namespace msk::io::vtk_detail
