#include "table_files.hpp"

#include <io/error.hpp>
#include <io/mot.hpp>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>

namespace msk::analysis {
namespace {

constexpr double missing = std::numeric_limits<double>::quiet_NaN();

struct Table {
  std::vector<std::string> columns;
  io::CoordinateValues values;  // rows × columns, nan where a stage gave nothing
};

Table empty_table(std::vector<std::string> columns, size_t rows) {
  Table t{.columns = std::move(columns), .values = {}};
  t.values.setConstant(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(t.columns.size()), missing);
  return t;
}

size_t count_missing(const Table& t) {
  return static_cast<size_t>(t.values.unaryExpr([](double v) { return std::isnan(v) ? 1.0 : 0.0; }).sum());
}

// The shortest text that reads back as the same double ("nan" for a missing cell).
std::string number(double v) {
  if (std::isnan(v)) return "nan";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return {buf, r.ptr};
}

// fibre_000, fibre_001, ... (more digits past 999).
std::string fibre_label(size_t f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "fibre_%03zu", f);
  return buf;
}

struct Emit {
  const TableWriter& w;
  std::vector<double> times() const {
    std::vector<double> t;
    for (const uint64_t f : w.rows) t.push_back(w.tables.time_of(f));
    return t;
  }
  std::filesystem::path sto(const std::string& file, const std::string& name, const Table& t,
                            const std::vector<std::string>& text, bool degrees,
                            std::vector<uint8_t> translational = {}) const {
    io::CoordinateTrial trial{.name = name, .names = t.columns, .times_s = times(), .values = t.values};
    trial.translational = translational.empty() ? std::vector<uint8_t>(t.columns.size(), 1) : std::move(translational);
    const auto path = w.dir / file;
    io::write_mot(path, trial, {.in_degrees = degrees, .keep_header = false, .description = text});
    return path;
  }
  std::filesystem::path csv(const std::string& file, const Table& t) const {
    const auto path = w.dir / file;
    std::ofstream out(path, std::ios::binary);
    if (!out) throw io::IoError(path.string() + ": cannot be written");
    out << "time";
    for (const auto& c : t.columns) out << ',' << c;
    out << '\n';
    const auto ts = times();
    for (Eigen::Index r = 0; r < t.values.rows(); ++r) {
      out << number(ts[static_cast<size_t>(r)]);
      for (Eigen::Index c = 0; c < t.values.cols(); ++c) out << ',' << number(t.values(r, c));
      out << '\n';
    }
    if (!out.flush()) throw io::IoError(path.string() + ": cannot be written");
    return path;
  }
  Eigen::Index row_of(uint64_t frame) const {
    return static_cast<Eigen::Index>(std::lower_bound(w.rows.begin(), w.rows.end(), frame) - w.rows.begin());
  }
};

// The lines' column labels: a line's own name, or <muscle>_<line> when two muscles share it.
std::vector<std::pair<std::string, std::string>> line_columns(const std::vector<std::string>& order,
                                                              const std::map<std::string, MuscleFigures>& muscles,
                                                              std::vector<std::string>& labels) {
  std::vector<std::pair<std::string, std::string>> keys;  // (muscle, line)
  for (const auto& m : order)
    for (const auto& [frame, lines] : muscles.at(m).lines)
      for (const auto& l : lines)
        if (std::find(keys.begin(), keys.end(), std::make_pair(m, l.name)) == keys.end()) keys.emplace_back(m, l.name);
  std::map<std::string, int> uses;
  for (const auto& k : keys) ++uses[k.second];
  for (const auto& [m, l] : keys) labels.push_back(uses[l] > 1 ? m + "_" + l : l);
  return keys;
}

}  // namespace

void TableWriter::coordinates(const std::map<uint64_t, CoordinateRow>& frames, const std::vector<std::string>& text) {
  const Emit e{*this};
  Table t = empty_table(frames.begin()->second.names, rows.size());
  std::vector<uint8_t> translational;
  for (const auto& n : t.columns) translational.push_back(io::is_translational_coordinate_name(n) ? 1 : 0);
  for (const auto& [frame, row] : frames)
    for (size_t k = 0; k < row.names.size(); ++k) {
      const auto c = std::find(t.columns.begin(), t.columns.end(), row.names[k]);
      if (c != t.columns.end()) t.values(e.row_of(frame), c - t.columns.begin()) = row.values[k];
    }
  written.missing_cells += count_missing(t);
  written.files.push_back(e.sto(trial + "_ik.mot", "Coordinates", t, text, true, translational));
}

void TableWriter::lines(const std::vector<std::string>& order, const std::map<std::string, MuscleFigures>& muscles,
                        const std::vector<std::string>& text) {
  std::vector<std::string> labels;
  const auto keys = line_columns(order, muscles, labels);
  if (keys.empty()) return;
  const Emit e{*this};
  std::vector<std::string> coordinates;  // in the order the lines give them, first seen first
  for (const auto& m : order)
    for (const auto& [frame, lines] : muscles.at(m).lines)
      for (const auto& l : lines)
        for (const auto& [q, r] : l.moment_arms_m)
          if (std::find(coordinates.begin(), coordinates.end(), q) == coordinates.end()) coordinates.push_back(q);
  Table length = empty_table(labels, rows.size());
  std::vector<Table> arms(coordinates.size(), empty_table(labels, rows.size()));
  for (size_t c = 0; c < keys.size(); ++c)
    for (const auto& [frame, lines] : muscles.at(keys[c].first).lines)
      for (const auto& l : lines) {
        if (l.name != keys[c].second) continue;
        const auto r = e.row_of(frame);
        length.values(r, static_cast<Eigen::Index>(c)) = l.length_m;
        for (size_t q = 0; q < coordinates.size(); ++q) {
          const auto it = l.moment_arms_m.find(coordinates[q]);
          arms[q].values(r, static_cast<Eigen::Index>(c)) = it == l.moment_arms_m.end() ? 0.0 : it->second;
        }
      }
  written.missing_cells += count_missing(length);
  written.files.push_back(e.sto(trial + "_MuscleAnalysis_Length.sto", "Length", length, text, false));
  for (size_t q = 0; q < coordinates.size(); ++q)
    written.files.push_back(e.sto(trial + "_MuscleAnalysis_MomentArm_" + coordinates[q] + ".sto",
                                  "MomentArm_" + coordinates[q], arms[q], text, false));
}

void TableWriter::fibres(const std::string& muscle, const MuscleFigures& figures) {
  if (figures.fibres.empty()) return;
  const Emit e{*this};
  const size_t n = figures.rest_lengths.size();
  std::vector<std::string> labels;
  for (size_t f = 0; f < n; ++f) labels.push_back(fibre_label(f));
  Table length = empty_table(labels, rows.size()), strain = empty_table(labels, rows.size());
  for (const auto& [frame, lengths] : figures.fibres) {
    const auto r = e.row_of(frame);
    for (size_t f = 0; f < std::min(n, lengths.size()); ++f) {
      length.values(r, static_cast<Eigen::Index>(f)) = lengths[f];
      strain.values(r, static_cast<Eigen::Index>(f)) = lengths[f] / figures.rest_lengths[f] - 1.0;
    }
  }
  written.missing_cells += count_missing(length);
  const std::string stem = trial + "_" + muscle;
  const std::vector<std::string> text{"", "Fibre lengths of muscle " + muscle + " (m), one column per fibre.", ""};
  const std::vector<std::string> strain_text{
      "", "Fibre strains of muscle " + muscle + ": length / rest length - 1, one column per fibre.", ""};
  written.files.push_back(e.sto(stem + "_FibreLength.sto", "FibreLength", length, text, false));
  written.files.push_back(e.csv(stem + "_FibreLength.csv", length));
  written.files.push_back(e.sto(stem + "_FibreStrain.sto", "FibreStrain", strain, strain_text, false));
  written.files.push_back(e.csv(stem + "_FibreStrain.csv", strain));
  std::vector<std::string> coordinates;  // first seen first
  for (const auto& [frame, arms] : figures.fibre_moment_arms)
    for (const auto& [q, r] : arms)
      if (std::find(coordinates.begin(), coordinates.end(), q) == coordinates.end()) coordinates.push_back(q);
  for (const auto& q : coordinates) {
    Table arms = empty_table(labels, rows.size());
    for (const auto& [frame, by_coordinate] : figures.fibre_moment_arms)
      if (const auto it = by_coordinate.find(q); it != by_coordinate.end())
        for (size_t f = 0; f < std::min(n, it->second.size()); ++f)
          arms.values(e.row_of(frame), static_cast<Eigen::Index>(f)) = it->second[f];
    written.missing_cells += count_missing(arms);
    const std::vector<std::string> arm_text{"",
                                            "Fibre moment arms of muscle " + muscle + " about " + q +
                                                " (m, -dl/dq through the deformation), one column per fibre.",
                                            ""};
    written.files.push_back(
        e.sto(stem + "_FibreMomentArm_" + q + ".sto", "FibreMomentArm_" + q, arms, arm_text, false));
    written.files.push_back(e.csv(stem + "_FibreMomentArm_" + q + ".csv", arms));
  }
}

}  // namespace msk::analysis
