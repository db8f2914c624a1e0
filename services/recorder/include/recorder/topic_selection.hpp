#pragma once
/// \file Which topics a recorder records or a player plays: allow and deny lists, exact
/// names and regular expressions (ECMAScript, matched against the whole name).
#include <regex>
#include <string>
#include <vector>

namespace msk::recorder {

/// Topic names and patterns. Built with designated initialisers.
struct TopicSelectionOptions {
  std::vector<std::string> topics;           ///< exact names to take; with `regexes` empty: all when both empty
  std::vector<std::string> regexes;          ///< patterns to take
  std::vector<std::string> exclude_topics;   ///< exact names to leave out (wins over the allow lists)
  std::vector<std::string> exclude_regexes;  ///< patterns to leave out
};

/// A compiled selection.
class TopicSelection {
 public:
  /// \throws RecorderError naming the pattern when a regular expression does not compile.
  explicit TopicSelection(TopicSelectionOptions options = {});
  /// Whether `topic` is selected: not denied, and allowed (everything is allowed when no
  /// allow list is given).
  bool matches(const std::string& topic) const;

 private:
  TopicSelectionOptions options_;
  std::vector<std::regex> allow_;
  std::vector<std::regex> deny_;
};

}  // namespace msk::recorder
