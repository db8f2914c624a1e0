#include <analysis/trial_tables.hpp>

#include <io/mot.hpp>

#include "table_files.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

namespace msk::analysis {
namespace {

// The free text OpenSim's analyses put before endheader: what the table is, and its units.
const std::vector<std::string> muscle_analysis_text{"",
                                                    "Lengths and moment arms of the muscles' lines of action "
                                                    "(msk-analyze), the moment arms by OpenSim's definition -dl/dq.",
                                                    "Units are S.I. units (second, meters, Newtons, ...)", ""};
const std::vector<std::string> ik_text{"", "Units are S.I. units (second, meters, Newtons, ...)",
                                       "Angles are in degrees.", ""};

bool plain_stem(const std::string& s) {
  return !s.empty() && std::none_of(s.begin(), s.end(), [](char c) { return c == '/' || std::isspace(c); });
}

}  // namespace

TrialTables::TrialTables(std::string trial, double rate_hz, double start_s)
    : trial_(std::move(trial)), rate_hz_(rate_hz), start_s_(start_s) {
  if (!plain_stem(trial_))
    throw std::invalid_argument("trial name '" + trial_ + "' is empty or holds '/' or whitespace");
  if (!(rate_hz_ > 0) || !std::isfinite(rate_hz_))
    throw std::invalid_argument("trial " + trial_ + ": frame rate " + std::to_string(rate_hz_) + " Hz");
  if (!std::isfinite(start_s_)) throw std::invalid_argument("trial " + trial_ + ": its start time is not finite");
}

void TrialTables::add_coordinates(uint64_t frame, const std::vector<std::string>& names,
                                  const std::vector<double>& values) {
  if (names.size() != values.size())
    throw std::invalid_argument("frame " + std::to_string(frame) + ": " + std::to_string(names.size()) +
                                " coordinate names for " + std::to_string(values.size()) + " values");
  for (const auto& n : names)
    if (n.empty()) throw std::invalid_argument("frame " + std::to_string(frame) + ": a coordinate has no name");
  coordinates_[frame] = {names, values};
}

void TrialTables::add_lines(uint64_t frame, const std::string& muscle, std::vector<LineFigures> lines) {
  muscles_[muscle].lines[frame] = std::move(lines);
}

void TrialTables::add_fibres(uint64_t frame, const std::string& muscle, std::vector<double> lengths,
                             const std::vector<double>& rest_lengths,
                             std::map<std::string, std::vector<double>> moment_arms) {
  const std::string where = "muscle " + muscle + " frame " + std::to_string(frame);
  if (lengths.size() != rest_lengths.size())
    throw std::invalid_argument(where + ": " + std::to_string(lengths.size()) + " fibre lengths for " +
                                std::to_string(rest_lengths.size()) + " rest lengths");
  for (const double r : rest_lengths)
    if (!(r > 0) || !std::isfinite(r)) throw std::invalid_argument(where + ": a rest length is not positive");
  for (const auto& [q, r] : moment_arms)
    if (r.size() != lengths.size())
      throw std::invalid_argument(where + ": " + std::to_string(r.size()) + " moment arms about " + q + " for " +
                                  std::to_string(lengths.size()) + " fibres");
  auto& m = muscles_[muscle];
  if (m.rest_lengths.empty()) m.rest_lengths = rest_lengths;
  m.fibres[frame] = std::move(lengths);
  if (!moment_arms.empty()) m.fibre_moment_arms[frame] = std::move(moment_arms);
}

std::vector<uint64_t> TrialTables::frames() const {
  std::set<uint64_t> all;
  for (const auto& [f, c] : coordinates_) all.insert(f);
  for (const auto& [name, m] : muscles_) {
    for (const auto& [f, l] : m.lines) all.insert(f);
    for (const auto& [f, l] : m.fibres) all.insert(f);
  }
  return {all.begin(), all.end()};
}

std::vector<std::string> TrialTables::muscles() const {
  std::vector<std::string> out;
  for (const auto& m : muscle_order_)
    if (muscles_.count(m)) out.push_back(m);
  for (const auto& [name, m] : muscles_)
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
  return out;
}

const MuscleFigures* TrialTables::figures(const std::string& muscle) const {
  const auto it = muscles_.find(muscle);
  return it == muscles_.end() ? nullptr : &it->second;
}

TablesWritten TrialTables::write(const std::filesystem::path& dir) const {
  std::filesystem::create_directories(dir);
  TablesWritten out;
  const auto rows = frames();
  out.frames = rows.size();
  TableWriter files{dir, trial_, *this, rows, out};
  if (!coordinates_.empty()) files.coordinates(coordinates_, ik_text);
  files.lines(muscles(), muscles_, muscle_analysis_text);
  for (const auto& name : muscles()) files.fibres(name, muscles_.at(name));
  return out;
}

}  // namespace msk::analysis
