// Patient landmarks and marker mappings from CSV files (see scaling/patient_landmarks.hpp).
#include <scaling/patient_landmarks.hpp>

#include "csv_table.hpp"

#include <cmath>
#include <stdexcept>

namespace msk::scaling {

namespace {

// A weight scales a landmark's share of the fit, so zero or negative would silently drop or
// invert it: refuse rather than guess.
double checked_weight(const csv::Table& table, const csv::Row& row) {
  const double w = table.number(row, "weight", 1.0);
  if (!(w > 0)) table.fail(row.line, "weight must be > 0, got " + std::string(table.cell(row, "weight").substr(0, 40)));
  return w;
}

// The skin offset only means something for skin markers; a non-zero offset on a bony or derived
// point is almost certainly a mislabelled kind, which would misplace the point by that offset.
double checked_offset(const csv::Table& table, const csv::Row& row, const char* column, LandmarkKind kind,
                      double to_m) {
  const double offset = table.number(row, column, 0.0);
  if (offset < 0) table.fail(row.line, std::string(column) + " must be >= 0");
  if (offset != 0 && kind != LandmarkKind::skin)
    table.fail(row.line, std::string(column) + " given for a non-skin landmark");
  return offset * to_m;
}

// Remembers the line of each name so that a duplicate names both lines.
void check_unique(const csv::Table& table, std::map<std::string, uint64_t>& seen, const std::string& name,
                  uint64_t line, const char* what) {
  const auto [it, inserted] = seen.emplace(name, line);
  if (!inserted)
    table.fail(line,
               std::string("duplicate ") + what + " '" + name + "' (first on line " + std::to_string(it->second) + ")");
}

}  // namespace

const PatientLandmark* PatientLandmarks::find(const std::string& name) const {
  for (const auto& l : landmarks)
    if (l.name == name) return &l;
  return nullptr;
}

PatientLandmarks read_landmarks_csv(const std::filesystem::path& path, double unit_m) {
  if (!(unit_m > 0) || !std::isfinite(unit_m))
    throw std::invalid_argument("read_landmarks_csv: unit_m must be a positive finite number");
  const csv::Table table(path, {"name", "x", "y", "z", "kind", "offset", "weight"}, {"name", "x", "y", "z"});
  PatientLandmarks out;
  out.source = table.file();
  std::map<std::string, uint64_t> seen;
  for (const auto& row : table.rows()) {
    PatientLandmark l;
    l.name = std::string(table.cell(row, "name"));
    if (l.name.empty()) table.fail(row.line, "empty name");
    check_unique(table, seen, l.name, row.line, "landmark");
    l.position = Eigen::Vector3d(table.number(row, "x"), table.number(row, "y"), table.number(row, "z")) * unit_m;
    // Huge coordinates times unit_m can still overflow to infinity.
    if (!l.position.allFinite()) table.fail(row.line, "position is not finite in metres");
    l.kind = table.kind(row, "kind", LandmarkKind::bony);
    l.skin_offset_m = checked_offset(table, row, "offset", l.kind, unit_m);
    l.weight = checked_weight(table, row);
    out.landmarks.push_back(std::move(l));
  }
  // A landmark file without landmarks cannot drive a scaling; say so here rather than later.
  if (out.landmarks.empty()) table.fail(1, "no landmarks in the file");
  return out;
}

std::vector<MarkerMapping> read_marker_mapping(const std::filesystem::path& path) {
  const csv::Table table(path, {"marker", "landmark", "kind", "offset_mm", "weight"}, {"marker", "landmark"});
  std::vector<MarkerMapping> out;
  std::map<std::string, uint64_t> seen;
  for (const auto& row : table.rows()) {
    MarkerMapping m;
    m.marker = std::string(table.cell(row, "marker"));
    m.landmark = std::string(table.cell(row, "landmark"));
    if (m.marker.empty()) table.fail(row.line, "empty marker");
    if (m.landmark.empty()) table.fail(row.line, "empty landmark");
    // One marker may stand for two landmarks, but one landmark cannot have two positions.
    check_unique(table, seen, m.landmark, row.line, "landmark");
    m.kind = table.kind(row, "kind", LandmarkKind::skin);
    m.skin_offset_m = checked_offset(table, row, "offset_mm", m.kind, 0.001);
    m.weight = checked_weight(table, row);
    out.push_back(std::move(m));
  }
  if (out.empty()) table.fail(1, "no mappings in the file");
  return out;
}

}  // namespace msk::scaling
