#include <fusion/source/perturb.hpp>

#include <random>
#include <regex>
#include <stdexcept>

namespace msk::fusion::source {
namespace {

Eigen::Index marker_of(const io::MarkerTrial& trial, const std::string& name, const std::string& what) {
  const auto i = trial.marker_index(name);
  if (!i) throw std::invalid_argument(what + ": marker " + name + " is not in " + trial.source);
  return *i;
}

void swap_markers(io::MarkerTrial& trial, const MarkerSwap& s) {
  const std::string what = "swap " + s.a + "," + s.b + ":" + std::to_string(s.first) + ":" + std::to_string(s.count);
  const Eigen::Index a = marker_of(trial, s.a, what), b = marker_of(trial, s.b, what);
  if (s.first < 0 || s.count < 1 || s.first + s.count > trial.frame_count())
    throw std::invalid_argument(what + ": frames outside the trial's " + std::to_string(trial.frame_count()));
  for (Eigen::Index f = s.first; f < s.first + s.count; ++f) {
    const bool va = trial.is_valid(f, a), vb = trial.is_valid(f, b);
    const Eigen::Vector3d pa = trial.position(f, a), pb = trial.position(f, b);
    vb ? trial.set_position(f, a, pb) : trial.set_gap(f, a);
    va ? trial.set_position(f, b, pa) : trial.set_gap(f, b);
  }
}

}  // namespace

MarkerSwap parse_marker_swap(const std::string& text) {
  static const std::regex form(R"(^([^,:]+),([^,:]+):(\d+):(\d+)$)");
  std::smatch m;
  if (!std::regex_match(text, m, form)) throw std::invalid_argument("--swap '" + text + "': expected A,B:FIRST:COUNT");
  return {.a = m[1], .b = m[2], .first = std::stoll(m[3]), .count = std::stoll(m[4])};
}

std::vector<std::string> perturb_markers(io::MarkerTrial& trial, const MarkerPerturbation& p) {
  if (!(p.drop_fraction >= 0 && p.drop_fraction <= 1))
    throw std::invalid_argument("marker drop fraction " + std::to_string(p.drop_fraction) + " is not within 0..1");
  std::vector<std::string> notes;
  for (const auto& s : p.swaps) {
    swap_markers(trial, s);
    notes.push_back("swapped " + s.a + " and " + s.b + " in rows " + std::to_string(s.first) + ".." +
                    std::to_string(s.first + s.count - 1));
  }
  if (p.drop_fraction == 0) return notes;
  std::mt19937_64 random(p.seed);
  std::bernoulli_distribution drop(p.drop_fraction);
  long long present = 0, removed = 0;
  for (Eigen::Index f = 0; f < trial.frame_count(); ++f)
    for (Eigen::Index m = 0; m < trial.marker_count(); ++m) {
      if (!trial.is_valid(f, m)) continue;
      ++present;
      if (drop(random)) trial.set_gap(f, m), ++removed;
    }
  notes.push_back("removed " + std::to_string(removed) + " of " + std::to_string(present) +
                  " marker samples at random (seed " + std::to_string(p.seed) + ")");
  return notes;
}

}  // namespace msk::fusion::source
