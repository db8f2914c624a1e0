#include <recorder/stream.hpp>
#include <recorder/topic_selection.hpp>

#include <algorithm>

namespace msk::recorder {
namespace {

std::vector<std::regex> compile(const std::vector<std::string>& patterns) {
  std::vector<std::regex> out;
  for (const auto& p : patterns) {
    try {
      out.emplace_back(p, std::regex::ECMAScript);
    } catch (const std::regex_error& e) {
      throw RecorderError("topic pattern '" + p + "' is not a regular expression: " + e.what());
    }
  }
  return out;
}

bool any_match(const std::vector<std::regex>& res, const std::string& topic) {
  return std::any_of(res.begin(), res.end(), [&](const std::regex& r) { return std::regex_match(topic, r); });
}

bool listed(const std::vector<std::string>& names, const std::string& topic) {
  return std::find(names.begin(), names.end(), topic) != names.end();
}

}  // namespace

TopicSelection::TopicSelection(TopicSelectionOptions options)
    : options_(std::move(options)), allow_(compile(options_.regexes)), deny_(compile(options_.exclude_regexes)) {}

bool TopicSelection::matches(const std::string& topic) const {
  if (listed(options_.exclude_topics, topic) || any_match(deny_, topic)) return false;
  if (options_.topics.empty() && options_.regexes.empty()) return true;
  return listed(options_.topics, topic) || any_match(allow_, topic);
}

}  // namespace msk::recorder
