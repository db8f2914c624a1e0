#include <model/muscle_share.hpp>

#include <algorithm>
#include <charconv>
#include <set>
#include <stdexcept>

namespace msk::model {
namespace {

constexpr int kMaxShards = 1024;

int parse_int(std::string_view text, std::string_view whole) {
  int v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size())
    throw std::invalid_argument("shard '" + std::string(whole) + "' is not I/N (e.g. 1/2)");
  return v;
}

std::vector<std::string> muscle_names(const PatientModel& model) {
  std::vector<std::string> names;
  for (const auto& m : model.muscles) names.push_back(m.name);
  return names;
}

// The names sorted, each once (a name repeated in a model counts once).
std::vector<std::string> distinct_sorted(std::vector<std::string> names) {
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

// The shard (1-based) of `muscle`, one of `order` (distinct_sorted): its position dealt
// round-robin.
int shard_in(const std::vector<std::string>& order, const std::string& muscle, int count) {
  const auto at = std::lower_bound(order.begin(), order.end(), muscle) - order.begin();
  return static_cast<int>(at % count) + 1;
}

}  // namespace

MuscleShare MuscleShare::named(std::vector<std::string> names) {
  if (names.empty()) throw std::invalid_argument("a muscle list names no muscle");
  std::sort(names.begin(), names.end());
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty()) throw std::invalid_argument("a muscle list has an empty name");
    if (i > 0 && names[i] == names[i - 1]) throw std::invalid_argument("a muscle list names '" + names[i] + "' twice");
  }
  MuscleShare s;
  s.names_ = std::move(names);
  return s;
}

MuscleShare MuscleShare::shard(int index, int count) {
  if (count < 1 || count > kMaxShards || index < 1 || index > count)
    throw std::invalid_argument("shard " + std::to_string(index) + "/" + std::to_string(count) +
                                " is not one of 1/N .. N/N with 1 <= N <= " + std::to_string(kMaxShards));
  MuscleShare s;
  s.index_ = index;
  s.count_ = count;
  return s;
}

MuscleShare MuscleShare::parse_shard(std::string_view text) {
  const auto slash = text.find('/');
  if (slash == std::string_view::npos)
    throw std::invalid_argument("shard '" + std::string(text) + "' is not I/N (e.g. 1/2)");
  return shard(parse_int(text.substr(0, slash), text), parse_int(text.substr(slash + 1), text));
}

MuscleShare MuscleShare::parse_names(std::string_view text) {
  std::vector<std::string> names;
  size_t start = 0;
  while (start <= text.size()) {
    const auto comma = std::min(text.find(',', start), text.size());
    names.emplace_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  try {
    return named(std::move(names));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("muscles '" + std::string(text) + "': " + e.what());
  }
}

std::vector<size_t> MuscleShare::select(const PatientModel& model) const {
  std::vector<size_t> out;
  const auto names = muscle_names(model);
  const auto order = distinct_sorted(names);
  for (size_t k = 0; k < names.size(); ++k) {
    const bool in = !names_.empty() ? std::binary_search(names_.begin(), names_.end(), names[k])
                                    : count_ == 1 || shard_in(order, names[k], count_) == index_;
    if (in) out.push_back(k);
  }
  return out;
}

std::vector<std::string> MuscleShare::missing(const PatientModel& model) const {
  std::vector<std::string> out;
  const auto names = muscle_names(model);
  const std::set<std::string> have(names.begin(), names.end());
  for (const auto& n : names_)
    if (!have.count(n)) out.push_back(n);
  return out;
}

std::string MuscleShare::describe() const {
  if (!names_.empty()) {
    std::string s = "muscles ";
    for (size_t i = 0; i < names_.size(); ++i) s += (i ? "," : "") + names_[i];
    return s;
  }
  if (count_ == 1) return "all muscles";
  return "shard " + std::to_string(index_) + "/" + std::to_string(count_);
}

int shard_of(const std::string& muscle, std::vector<std::string> names, int count) {
  if (count < 1) throw std::invalid_argument("a shard count must be at least 1");
  const auto order = distinct_sorted(std::move(names));
  if (!std::binary_search(order.begin(), order.end(), muscle))
    throw std::invalid_argument("muscle '" + muscle + "' is not in the list");
  return shard_in(order, muscle, count);
}

}  // namespace msk::model
