#include "verbs.hpp"

namespace msk::recorder::cli {

void TopicFlags::add_to(CLI::App& app) {
  app.add_option("--topic", selection.topics, "a topic to take (repeatable; default: every topic)");
  app.add_option("--regex", selection.regexes, "topics matching this regular expression (repeatable)");
  app.add_option("--exclude", selection.exclude_topics, "a topic to leave out (repeatable)");
  app.add_option("--exclude-regex", selection.exclude_regexes, "leave out topics matching this (repeatable)");
}

}  // namespace msk::recorder::cli
