// The bridge's log of bad input: counted always, printed at a bounded rate.
#include <viewer/problem_log.hpp>

namespace msk::viewer {

namespace {
constexpr size_t max_kept_lines = 1000;
}  // namespace

void ProblemLog::report(const std::string& kind, const std::string& message) {
  std::lock_guard lock(mutex_);
  auto& k = kinds_[kind];
  ++k.count;
  last_ = message;
  const auto now = clock_();
  if (now - k.window > std::chrono::seconds(1)) {
    k.window = now;
    k.in_window = 0;
  }
  // Bounded even when nobody takes the lines.
  if (k.in_window++ < burst_ && lines_.size() < max_kept_lines)
    lines_.push_back(message);
  else
    ++k.unlogged;
}

std::vector<std::string> ProblemLog::take() {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out(lines_.begin(), lines_.end());
  lines_.clear();
  const auto now = clock_();
  for (auto& [name, k] : kinds_) {
    // Once per window of the kind, so a steady stream of bad samples gives a line a second.
    if (k.unlogged == 0 || now - k.window < std::chrono::seconds(1)) continue;
    out.push_back("... and " + std::to_string(k.unlogged) + " more of kind '" + name + "' (" + std::to_string(k.count) +
                  " in all)");
    k.unlogged = 0;
  }
  return out;
}

std::map<std::string, uint64_t> ProblemLog::counts() const {
  std::lock_guard lock(mutex_);
  std::map<std::string, uint64_t> out;
  for (const auto& [name, k] : kinds_) out[name] = k.count;
  return out;
}

std::string ProblemLog::last() const {
  std::lock_guard lock(mutex_);
  return last_;
}

}  // namespace msk::viewer
