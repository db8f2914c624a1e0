// self_contained_idl: a type's IDL file with the wire contract's includes inlined once
// and no preprocessor line left; playback_qos: the QoS a player replays a stream with.
#include <recorder/stream.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <string>

#include "recorder/recorder_test_support.hpp"

namespace {

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

const bus::TypeSupport& support(const char* name) {
  const bus::TypeSupport* t = bus::find_type_support(name);
  if (t == nullptr) throw std::runtime_error(std::string("no type support for ") + name);
  return *t;
}

TEST(recorder_schema, WireContractHasTheTypesTheTestsUse) {
  for (const char* name : {"msk::MarkerFrame", "msk::MeshPart", "msk::ModelInfo"}) {
    const bus::TypeSupport* t = bus::find_type_support(name);
    ASSERT_NE(t, nullptr) << name;
    EXPECT_NE(std::string(t->idl_text).find("#include \"common.idl\""), std::string::npos) << name;
  }
  EXPECT_EQ(bus::find_type_support("msk::NoSuchType"), nullptr);
}

TEST(recorder_schema, MarkerFrameInlinesCommonIdlOnce) {
  const std::string idl = msk::recorder::self_contained_idl(support("msk::MarkerFrame"));
  EXPECT_EQ(count(idl, "#include"), 0u);
  // The type's own file is there...
  EXPECT_EQ(count(idl, "struct MarkerFrame {"), 1u);
  EXPECT_EQ(count(idl, "struct MarkerSet {"), 1u);
  // ... and the definitions it includes from common.idl, once, before their use.
  EXPECT_EQ(count(idl, "struct FrameHeader {"), 1u) << "the IDL:\n" << idl;
  EXPECT_EQ(count(idl, "struct Vec3 {"), 1u);
  EXPECT_EQ(count(idl, "struct Pose {"), 1u);
  EXPECT_LT(idl.find("struct FrameHeader {"), idl.find("struct MarkerFrame {"));
}

TEST(recorder_schema, EveryContractTypeStandsAlone) {
  for (const bus::TypeSupport* t : bus::all_type_supports()) {
    SCOPED_TRACE(t->type_name);
    const std::string idl = msk::recorder::self_contained_idl(*t);
    EXPECT_EQ(count(idl, "#include"), 0u);
    EXPECT_EQ(count(idl, "\n#"), 0u) << "a preprocessor line:\n" << idl;
    EXPECT_EQ(count(idl, "../"), 0u) << "a reference outside the repository:\n" << idl;
    // The type's own struct is defined once (its scoped name's last part).
    const std::string name = std::string(t->type_name).substr(std::string(t->type_name).rfind(':') + 1);
    EXPECT_EQ(count(idl, "struct " + name + " {"), 1u);
    // Every file that includes common.idl carries its definitions, once.
    if (std::string(t->idl_text).find("#include \"common.idl\"") != std::string::npos) {
      EXPECT_EQ(count(idl, "struct FrameHeader {"), 1u);
    }
  }
}

TEST(recorder_schema, SameFileTwiceGivesTheSameText) {
  // Two types of one file (model.idl) share the whole file's text.
  EXPECT_EQ(msk::recorder::self_contained_idl(support("msk::MeshPart")),
            msk::recorder::self_contained_idl(support("msk::ModelInfo")));
}

using msk::recorder::playback_qos;

TEST(recorder_playback_qos, VolatileStreamsReplayKeepAll) {
  for (auto reliability : {bus::Reliability::best_effort, bus::Reliability::reliable}) {
    for (int32_t history : {-1, 0, 1, 5}) {
      msk::recorder::StreamInfo s = recorder_test::stream("motion/markers", "msk::MarkerFrame");
      s.qos = {.reliability = reliability,
               .durability = bus::Durability::volatile_,
               .history_depth = history,
               .liveliness_lease = std::chrono::milliseconds{500}};
      const bus::QosSettings q = playback_qos(s);
      EXPECT_EQ(q.reliability, reliability);
      EXPECT_EQ(q.durability, bus::Durability::volatile_);
      EXPECT_EQ(q.history_depth, 0) << "recorded history " << history;
      EXPECT_EQ(q.liveliness_lease.count(), 0);
    }
  }
}

TEST(recorder_playback_qos, TransientLocalStreamsKeepTheirHistory) {
  const std::pair<int32_t, int32_t> cases[] = {{-1, 1}, {0, 0}, {1, 1}, {5, 5}};
  for (auto reliability : {bus::Reliability::best_effort, bus::Reliability::reliable}) {
    for (const auto& [recorded, replayed] : cases) {
      msk::recorder::StreamInfo s = recorder_test::stream("model/info", "msk::ModelInfo");
      s.qos = {.reliability = reliability, .durability = bus::Durability::transient_local, .history_depth = recorded};
      const bus::QosSettings q = playback_qos(s);
      EXPECT_EQ(q.reliability, reliability);
      EXPECT_EQ(q.durability, bus::Durability::transient_local);
      EXPECT_EQ(q.history_depth, replayed) << "recorded history " << recorded;
    }
  }
}

}  // namespace
