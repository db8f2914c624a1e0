// channel_metadata / stream_from_channel: every combination of reliability, durability,
// history and sequence source survives the round trip with the writer GUID; malformed
// metadata throws RecorderError naming the channel's topic.
#include <recorder/stream.hpp>

#include <gtest/gtest.h>

#include <string>

#include "recorder/recorder_test_support.hpp"

namespace {

using msk::recorder::RecorderError;
using msk::recorder::StreamInfo;

mcap::Channel channel_of(const StreamInfo& s, uint16_t id = 7) {
  return {.id = id,
          .schema_id = 1,
          .topic = s.topic,
          .message_encoding = msk::recorder::message_encoding,
          .metadata = msk::recorder::channel_metadata(s)};
}

TEST(recorder_stream_metadata, RoundTripOfEveryQosCombination) {
  int cases = 0;
  for (auto reliability : {bus::Reliability::best_effort, bus::Reliability::reliable}) {
    for (auto durability : {bus::Durability::volatile_, bus::Durability::transient_local}) {
      for (int32_t history : {-1, 0, 5}) {
        for (bool dds_sequence : {false, true}) {
          for (uint8_t seed : {uint8_t{0}, uint8_t{3}, uint8_t{0xf0}}) {
            SCOPED_TRACE("case " + std::to_string(cases));
            StreamInfo s = recorder_test::stream("motion/markers", "msk::MarkerFrame", seed);
            s.qos.reliability = reliability;
            s.qos.durability = durability;
            s.qos.history_depth = history;
            s.dds_sequence = dds_sequence;
            const auto meta = msk::recorder::channel_metadata(s);
            EXPECT_EQ(meta.at("dds.type"), "msk::MarkerFrame");
            EXPECT_EQ(meta.at("dds.writer"), s.writer.to_string());
            EXPECT_EQ(meta.at("dds.sequence"), dds_sequence ? "dds" : "recorder");
            const StreamInfo back = msk::recorder::stream_from_channel(channel_of(s), "msk::MarkerFrame");
            EXPECT_EQ(back.topic, s.topic);
            EXPECT_EQ(back.type_name, s.type_name);
            EXPECT_EQ(back.writer, s.writer);
            EXPECT_EQ(back.qos.reliability, reliability);
            EXPECT_EQ(back.qos.durability, durability);
            EXPECT_EQ(back.qos.history_depth, history);
            EXPECT_EQ(back.dds_sequence, dds_sequence);
            ++cases;
          }
        }
      }
    }
  }
  EXPECT_EQ(cases, 2 * 2 * 3 * 2 * 3);
}

TEST(recorder_stream_metadata, HistoryAndGuidText) {
  StreamInfo s = recorder_test::stream("model/meshes", "msk::MeshPart", 0);
  s.qos.history_depth = -1;
  EXPECT_EQ(msk::recorder::channel_metadata(s).at("dds.history"), "unknown");
  s.qos.history_depth = 0;
  EXPECT_EQ(msk::recorder::channel_metadata(s).at("dds.history"), "keep_all");
  s.qos.history_depth = 5;
  EXPECT_EQ(msk::recorder::channel_metadata(s).at("dds.history"), "keep_last 5");
  EXPECT_EQ(msk::recorder::channel_metadata(s).at("dds.writer"), "00000000.00000000.00000000.00000000");
  s.writer = recorder_test::guid(1);
  EXPECT_EQ(msk::recorder::channel_metadata(s).at("dds.writer"), "01122334.45566778.899aabbc.cddeef00");
}

TEST(recorder_stream_metadata, TypeFromMetadataOrSchema) {
  StreamInfo s = recorder_test::stream("model/info", "msk::ModelInfo");
  mcap::Channel c = channel_of(s);
  // dds.type wins over the schema name; without it the schema name is used.
  EXPECT_EQ(msk::recorder::stream_from_channel(c, "msk::Other").type_name, "msk::ModelInfo");
  c.metadata.erase("dds.type");
  EXPECT_EQ(msk::recorder::stream_from_channel(c, "msk::ModelInfo").type_name, "msk::ModelInfo");
  // A missing dds.sequence means the recorder's own count.
  c.metadata.erase("dds.sequence");
  EXPECT_FALSE(msk::recorder::stream_from_channel(c, "msk::ModelInfo").dds_sequence);
  // Neither a dds.type nor a schema name: no type.
  EXPECT_THROW(msk::recorder::stream_from_channel(c, ""), RecorderError);
}

/// The message of the RecorderError that `c` gives, or "" when it gives none.
std::string error_of(const mcap::Channel& c) {
  try {
    (void)msk::recorder::stream_from_channel(c, "msk::MarkerFrame");
  } catch (const RecorderError& e) {
    return e.what();
  }
  return "";
}

TEST(recorder_stream_metadata, MissingKeysThrowNamingTheTopic) {
  const StreamInfo s = recorder_test::stream("motion/markers", "msk::MarkerFrame");
  for (const char* key : {"dds.writer", "dds.reliability", "dds.durability", "dds.history"}) {
    SCOPED_TRACE(key);
    mcap::Channel c = channel_of(s);
    c.metadata.erase(key);
    const std::string what = error_of(c);
    EXPECT_NE(what.find("motion/markers"), std::string::npos) << what;
    EXPECT_NE(what.find(key), std::string::npos) << what;
  }
}

TEST(recorder_stream_metadata, BadValuesThrowNamingTheTopic) {
  const StreamInfo s = recorder_test::stream("motion/markers", "msk::MarkerFrame");
  const std::pair<const char*, const char*> bad[] = {
      {"dds.writer", "not a guid"},
      {"dds.writer", "01122334.45566778.8999aabb.ccddee"},      // 15 bytes
      {"dds.writer", "01122334.45566778.8999aabb.ccddeeffaa"},  // 17 bytes
      {"dds.writer", "0112233g.45566778.8999aabb.ccddeeff"},    // not hex
      {"dds.writer", "-1122334.45566778.8999aabb.ccddeeff"},
      {"dds.history", "keep_last x"},
      {"dds.history", "keep_last 0"},
      {"dds.history", "keep_last -3"},
      {"dds.history", "keep_last 5x"},
      {"dds.history", "keep_last"},
      {"dds.history", "forever"},
      {"dds.durability", "persistent"},
      {"dds.durability", ""},
      {"dds.reliability", "sometimes"},
  };
  for (const auto& [key, value] : bad) {
    SCOPED_TRACE(std::string(key) + " = '" + value + "'");
    mcap::Channel c = channel_of(s);
    c.metadata[key] = value;
    const std::string what = error_of(c);
    EXPECT_NE(what.find("motion/markers"), std::string::npos) << what;
    EXPECT_NE(what.find(key), std::string::npos) << what;
  }
}

}  // namespace
