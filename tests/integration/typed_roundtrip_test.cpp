// Every topic type of the wire contract crosses the bus intact on every vendor pair,
// with in-process participants.
#include <harness/bus_fixture.hpp>

#include <bus/reader.hpp>
#include <bus/writer.hpp>
#include <wire/testing.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>

namespace {

using namespace msk::testing;

template <class T>
class TypedRoundTrip : public ::testing::Test {};

using TopicTypes = ::testing::Types<MSK_WIRE_TOPIC_TYPES>;
TYPED_TEST_SUITE(TypedRoundTrip, TopicTypes);

// Two keyed instances per type; model QoS (transient-local) so nothing depends on
// the start-up behaviour of volatile cross-vendor streams.
// Participants are shared by all types of one vendor pair (topics differ per type), so
// the binary does not churn through participants.
struct PairParticipants {
  explicit PairParticipants(const VendorPair& pair)
      : partition(unique_partition()),
        writer_side(test_options(pair.writer, partition)),
        reader_side(test_options(pair.reader, partition)) {}
  std::string partition;
  bus::Participant writer_side;
  bus::Participant reader_side;
};

// Owns the shared participants and deletes them after the last test, before the
// vendors' own static state is torn down at exit.
class SharedParticipants : public ::testing::Environment {
 public:
  PairParticipants& get(const VendorPair& pair) {
    auto& slot = cache_[pair.name()];
    if (!slot) slot = std::make_unique<PairParticipants>(pair);
    return *slot;
  }
  void TearDown() override { cache_.clear(); }

 private:
  std::map<std::string, std::unique_ptr<PairParticipants>> cache_;
};

auto* const g_shared = static_cast<SharedParticipants*>(::testing::AddGlobalTestEnvironment(new SharedParticipants));

PairParticipants& participants_for(const VendorPair& pair) { return g_shared->get(pair); }

template <class T>
void round_trip(const VendorPair& pair) {
  SCOPED_TRACE(pair.name());
  auto& wp = participants_for(pair).writer_side;
  auto& rp = participants_for(pair).reader_side;
  const std::string topic = topic_for_type("roundtrip/", bus::type_support<T>().type_name);
  bus::Writer<T> writer(wp, topic, bus::QosProfile::model);
  bus::Reader<T> reader(rp, topic, bus::QosProfile::model);
  ASSERT_TRUE(writer.wait_for_matched(1, kWait));
  ASSERT_TRUE(reader.wait_for_matched(1, kWait));

  const T first = msk::wire::testing::make_sample<T>(1, 5);
  const T second = msk::wire::testing::make_sample<T>(2, 7);
  ASSERT_NE(first, second);
  writer.write(first, 1'000'000'123);
  writer.write(second);

  std::vector<bus::Received<T>> got;
  while (got.size() < 2) {
    auto r = reader.take(kWait);
    ASSERT_TRUE(r.has_value()) << "received " << got.size() << " of 2 samples";
    got.push_back(std::move(*r));
  }
  const auto has = [&](const T& s) {
    return std::any_of(got.begin(), got.end(), [&](const auto& g) { return g.data == s; });
  };
  EXPECT_TRUE(has(first));
  EXPECT_TRUE(has(second));
  const auto stamped = std::find_if(got.begin(), got.end(), [&](const auto& g) { return g.data == first; });
  ASSERT_NE(stamped, got.end());
  EXPECT_EQ(stamped->info.source_stamp_ns, 1'000'000'123);
  EXPECT_NE(stamped->info.writer, bus::WriterGuid{});
  EXPECT_FALSE(reader.try_take().has_value());
}

TYPED_TEST(TypedRoundTrip, EveryVendorPair) {
  for (const VendorPair& pair : all_vendor_pairs()) round_trip<TypeParam>(pair);
}

}  // namespace
