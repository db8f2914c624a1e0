#pragma once
/// \file A mesh, or a set of polylines, with named per-point and per-cell data arrays, as mesh
/// files carry them.
#include <geometry/triangle_mesh.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace msk::io {

/// A named data array: `components` values per point (or per cell), row by row.
struct DataArray {
  std::string name;
  int components = 1;
  std::vector<double> values;
  bool operator==(const DataArray&) const = default;
};

/// A triangle mesh with its point and cell data.
struct PolyData {
  geometry::TriangleMesh mesh;
  std::vector<DataArray> point_data;
  std::vector<DataArray> cell_data;
};

/// Polylines (VTK "Lines" cells) with their point and cell data: each line lists the indices of
/// its points in order (any number of them, points may be shared); cell data has one tuple per
/// line.
struct PolyLines {
  geometry::VertexMatrix points;  ///< one row per point (m)
  std::vector<std::vector<int64_t>> lines;
  std::vector<DataArray> point_data;
  std::vector<DataArray> cell_data;
};

/// How to read a mesh file.
struct MeshReadOptions {
  /// Metres per file unit: coordinates are multiplied by it (0.001 for files in mm).
  double length_unit_m = 1.0;
};

}  // namespace msk::io
