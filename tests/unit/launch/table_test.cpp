// Conditions of `msk-launch wait` and the table and JSON of `msk-launch status`.
#include <launch/table.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace {

using msk::launch::Condition;
using msk::launch::Row;

std::vector<Row> rows() {
  return {
      {.service = "fusion", .host = "a", .process = "ready", .state = "ready", .pid = 10, .frames_out = 240},
      {.service = "wrapping", .host = "a", .process = "ready", .state = "degraded", .frames_out = 700, .restarts = 1},
      {.service = "fibres",
       .host = "b",
       .state = "ready",
       .frames_out = 650,
       .frames_dropped = 50,
       .message = "a \"quoted\"\tmessage"}};
}

TEST(Condition, ComparesSumsOfFieldsAndConstants) {
  EXPECT_TRUE(Condition("fusion.frames_out>=240").holds(rows()));
  EXPECT_FALSE(Condition("fusion.frames_out > 240").holds(rows()));
  EXPECT_TRUE(Condition("fibres.frames_out+fibres.frames_dropped==wrapping.frames_out").holds(rows()));
  EXPECT_TRUE(Condition("wrapping.restarts = 1").holds(rows()));
  EXPECT_TRUE(Condition("fusion.frames_out + 10 < 251").holds(rows()));
  EXPECT_TRUE(Condition("wrapping.frames_out+20 == fusion.frames_out*3").holds(rows()));
  EXPECT_TRUE(Condition("2*fibres.frames_dropped == 100").holds(rows()));
  EXPECT_EQ(Condition("fibres.frames_out+fibres.frames_dropped>=wrapping.frames_out").explain(rows()),
            "fibres.frames_out+fibres.frames_dropped>=wrapping.frames_out: 700 >= 700");
}

TEST(Condition, ComparesStates) {
  EXPECT_TRUE(Condition("wrapping.state==degraded").holds(rows()));
  EXPECT_TRUE(Condition("wrapping.process==ready").holds(rows()));
  EXPECT_TRUE(Condition("fibres.state!=starting").holds(rows()));
  EXPECT_FALSE(Condition("fibres.process==ready").holds(rows()));
}

TEST(Condition, AServiceNotYetSeenDoesNotHold) {
  EXPECT_FALSE(Condition("source.frames_out>=0").holds(rows()));
  EXPECT_FALSE(Condition("source.state==ready").holds(rows()));
  EXPECT_EQ(Condition("source.frames_out>=1").explain(rows()), "source.frames_out>=1: ? >= 1");
}

TEST(Condition, MalformedConditionsAreRefusedWithTheirText) {
  for (const char* bad : {"", "fusion.frames_out", "fusion.frames >= 1", "fusion.state >= ready", ">= 3",
                          "fusion.frames_out >= ", "a b >= 1", "fusion.frames_out*wrapping.frames_out > 1"}) {
    try {
      Condition c(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(Table, HasAHeaderAndARowPerService) {
  const auto text = msk::launch::format_table(rows());
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4);
  EXPECT_EQ(text.rfind("SERVICE", 0), 0u);
  EXPECT_NE(text.find("wrapping"), std::string::npos);
}

TEST(Table, JsonLinesEscapeStrings) {
  const auto json = msk::launch::format_json(rows());
  EXPECT_EQ(std::count(json.begin(), json.end(), '\n'), 3);
  EXPECT_NE(json.find(R"("message":"a \"quoted\"\u0009message")"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("service":"fusion","host":"a","process":"ready","state":"ready","pid":10)"),
            std::string::npos);
}

TEST(Table, FiguresFollowTheMessageAndAreJsonNumbers) {
  std::vector<Row> r = rows();
  r[0].message = "fusing";
  r[0].figures = {{"marker_error_rms", 0.0215, "m"}, {"markers_used", 39, ""}, {"gap", std::nan(""), "m"}};
  const auto text = msk::launch::format_table(r);
  EXPECT_NE(text.find("fusing; marker_error_rms 0.0215 m; markers_used 39; gap nan m"), std::string::npos) << text;
  const auto json = msk::launch::format_json(r);
  EXPECT_NE(json.find(R"("figures":[{"name":"marker_error_rms","value":0.0215,"unit":"m"},)"
                      R"({"name":"markers_used","value":39,"unit":""},{"name":"gap","value":null,"unit":"m"}]})"),
            std::string::npos)
      << json;
  EXPECT_NE(json.find(R"("figures":[]})"), std::string::npos);
}

}  // namespace
