// The reader API: blocking take with timeout, callbacks, waitsets, QoS profiles.
#include <harness/bus_fixture.hpp>

#include <bus/reader.hpp>
#include <bus/waitset.hpp>
#include <bus/writer.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>

namespace {

using namespace msk::testing;
using msk::wire::ServiceStatus;

ServiceStatus status(const std::string& service, uint64_t frames) {
  return {.service = service, .host = "test", .state = msk::wire::ServiceState::SERVICE_READY, .frames_out = frames};
}

using ReaderApi = BusPairTest;

TEST_P(ReaderApi, TakeTimesOutWithoutData) {
  bus::Reader<ServiceStatus> reader(reader_side(), "status/services", bus::QosProfile::status);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(reader.take(std::chrono::milliseconds(50)).has_value());
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(50));
}

// Five samples of one instance (DDS orders samples within an instance, not across
// instances) through a callback installed by `install`, which must see them in order.
template <class Install>
void expect_callback_sees_every_sample(bus::Participant& wp, bus::Participant& rp, const std::string& topic,
                                       Install install) {
  bus::Writer<ServiceStatus> writer(wp, topic, bus::qos_for(bus::QosProfile::stream, 32));
  bus::Reader<ServiceStatus> reader(rp, topic, bus::qos_for(bus::QosProfile::stream, 32));
  std::mutex mutex;
  std::vector<uint64_t> seen;
  install(reader, [&](bus::Received<ServiceStatus>&& r) {
    std::lock_guard lock(mutex);
    seen.push_back(r.data.frames_out);
  });
  ASSERT_TRUE(writer.wait_for_matched(1, kWait));
  ASSERT_TRUE(reader.wait_for_matched(1, kWait));
  for (uint64_t i = 0; i < 5; ++i) writer.write(status("svc", i));
  ASSERT_TRUE(wait_until(
      [&] {
        std::lock_guard lock(mutex);
        return seen.size() == 5;
      },
      kWait));
  std::lock_guard lock(mutex);
  EXPECT_EQ(seen, (std::vector<uint64_t>{0, 1, 2, 3, 4}));
}

TEST_P(ReaderApi, CallbackSeesEverySample) {
  expect_callback_sees_every_sample(writer_side(), reader_side(), "status/cb",
                                    [](auto& reader, auto cb) { reader.on_data(std::move(cb)); });
}

TEST_P(ReaderApi, InlineCallbackSeesEverySample) {
  expect_callback_sees_every_sample(writer_side(), reader_side(), "status/inline",
                                    [](auto& reader, auto cb) { reader.on_data_inline(std::move(cb)); });
}

TEST_P(ReaderApi, WaitSetWakesForAnyAttachedReader) {
  bus::Writer<ServiceStatus> wa(writer_side(), "status/a", bus::QosProfile::model);
  bus::Writer<ServiceStatus> wb(writer_side(), "status/b", bus::QosProfile::model);
  bus::Reader<ServiceStatus> ra(reader_side(), "status/a", bus::QosProfile::model);
  bus::Reader<ServiceStatus> rb(reader_side(), "status/b", bus::QosProfile::model);
  bus::WaitSet ws;
  ws.attach(ra);
  ws.attach(rb);
  ASSERT_TRUE(wb.wait_for_matched(1, kWait));
  ws.wait(std::chrono::milliseconds(0));  // consume the initial wake-up
  wb.write(status("b", 7));
  ASSERT_TRUE(wait_until(
      [&] {
        ws.wait(std::chrono::milliseconds(100));
        return rb.try_take().has_value();
      },
      kWait));
  EXPECT_FALSE(ra.try_take().has_value());
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, ReaderApi, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

TEST(Qos, ProfilesFollowTheDesign) {
  const auto model = bus::qos_for(bus::QosProfile::model);
  EXPECT_EQ(model.reliability, bus::Reliability::reliable);
  EXPECT_EQ(model.durability, bus::Durability::transient_local);
  EXPECT_EQ(model.history_depth, 1);
  const auto stream = bus::qos_for(bus::QosProfile::stream, 16);
  EXPECT_EQ(stream.reliability, bus::Reliability::reliable);
  EXPECT_EQ(stream.durability, bus::Durability::volatile_);
  EXPECT_EQ(stream.history_depth, 16);
  const auto st = bus::qos_for(bus::QosProfile::status);
  EXPECT_EQ(st.reliability, bus::Reliability::best_effort);
  EXPECT_GT(st.liveliness_lease.count(), 0);
}

}  // namespace
