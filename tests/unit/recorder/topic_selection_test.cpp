// TopicSelection: allow and deny lists of exact names and whole-name regular expressions;
// a deny entry wins over an allow entry; a pattern that does not compile is refused.
#include <recorder/stream.hpp>
#include <recorder/topic_selection.hpp>

#include <gtest/gtest.h>

#include <string>

namespace {

using msk::recorder::RecorderError;
using msk::recorder::TopicSelection;

TEST(recorder_topic_selection, EmptySelectsEverything) {
  const TopicSelection all;
  for (const char* t : {"motion/markers", "model/info", "", "x", "rt/anything/else"}) EXPECT_TRUE(all.matches(t)) << t;
}

TEST(recorder_topic_selection, ExactAllowList) {
  const TopicSelection s({.topics = {"motion/markers", "model/info"}});
  EXPECT_TRUE(s.matches("motion/markers"));
  EXPECT_TRUE(s.matches("model/info"));
  EXPECT_FALSE(s.matches("motion/markers2"));
  EXPECT_FALSE(s.matches("motion/marker"));
  EXPECT_FALSE(s.matches("model/meshes"));
  EXPECT_FALSE(s.matches(""));
}

TEST(recorder_topic_selection, RegexMatchesTheWholeName) {
  const TopicSelection s({.regexes = {"motion/.*"}});
  EXPECT_TRUE(s.matches("motion/markers"));
  EXPECT_TRUE(s.matches("motion/"));
  EXPECT_FALSE(s.matches("xmotion/markers"));
  EXPECT_FALSE(s.matches("model/motion/markers"));
  EXPECT_FALSE(s.matches("motion"));

  const TopicSelection part({.regexes = {"mark"}});
  EXPECT_FALSE(part.matches("motion/markers")) << "a pattern must match the whole name, not a part";
  EXPECT_TRUE(part.matches("mark"));
}

TEST(recorder_topic_selection, ExactAndRegexAllowListsCombine) {
  const TopicSelection s({.topics = {"model/info"}, .regexes = {"motion/(markers|regions)", "fibres/[0-9]+"}});
  EXPECT_TRUE(s.matches("model/info"));
  EXPECT_TRUE(s.matches("motion/markers"));
  EXPECT_TRUE(s.matches("motion/regions"));
  EXPECT_TRUE(s.matches("fibres/42"));
  EXPECT_FALSE(s.matches("fibres/4a"));
  EXPECT_FALSE(s.matches("motion/joints"));
  EXPECT_FALSE(s.matches("model/meshes"));
}

TEST(recorder_topic_selection, ExcludeWinsOverAllow) {
  const TopicSelection exact({.topics = {"motion/markers", "model/info"}, .exclude_topics = {"model/info"}});
  EXPECT_TRUE(exact.matches("motion/markers"));
  EXPECT_FALSE(exact.matches("model/info"));

  const TopicSelection by_regex({.regexes = {"motion/.*"}, .exclude_regexes = {".*/regions"}});
  EXPECT_TRUE(by_regex.matches("motion/markers"));
  EXPECT_FALSE(by_regex.matches("motion/regions"));

  const TopicSelection regex_over_exact({.topics = {"motion/regions"}, .exclude_regexes = {"motion/.*"}});
  EXPECT_FALSE(regex_over_exact.matches("motion/regions"));

  const TopicSelection exact_over_regex({.regexes = {"motion/.*"}, .exclude_topics = {"motion/markers"}});
  EXPECT_FALSE(exact_over_regex.matches("motion/markers"));
  EXPECT_TRUE(exact_over_regex.matches("motion/regions"));
}

TEST(recorder_topic_selection, ExcludeAloneSelectsTheRest) {
  const TopicSelection s({.exclude_topics = {"status/heartbeat"}, .exclude_regexes = {"debug/.*"}});
  EXPECT_TRUE(s.matches("motion/markers"));
  EXPECT_FALSE(s.matches("status/heartbeat"));
  EXPECT_FALSE(s.matches("debug/anything"));
  EXPECT_TRUE(s.matches("xdebug/anything")) << "an exclude pattern must match the whole name too";
}

TEST(recorder_topic_selection, BadRegexThrowsNamingThePattern) {
  for (const char* pattern : {"motion/(markers", "[a-", "*bad"}) {
    SCOPED_TRACE(pattern);
    for (bool exclude : {false, true}) {
      std::string what;
      try {
        const TopicSelection s(exclude ? msk::recorder::TopicSelectionOptions{.exclude_regexes = {"ok/.*", pattern}}
                                       : msk::recorder::TopicSelectionOptions{.regexes = {"ok/.*", pattern}});
        ADD_FAILURE() << "'" << pattern << "' compiled; ok/x selected: " << s.matches("ok/x");
      } catch (const RecorderError& e) {
        what = e.what();
      }
      EXPECT_NE(what.find(std::string("'") + pattern + "'"), std::string::npos) << "message: " << what;
    }
  }
}

}  // namespace
