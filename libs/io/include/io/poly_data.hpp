#pragma once
/// \file A mesh with named per-point and per-cell data arrays, as mesh files carry it.
#include <geometry/triangle_mesh.hpp>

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

/// How to read a mesh file.
struct MeshReadOptions {
  /// Metres per file unit: coordinates are multiplied by it (0.001 for files in mm).
  double length_unit_m = 1.0;
};

}  // namespace msk::io
