// The untyped path the recorder uses: CDR bytes out of one vendor, back in through
// the other, and discovery of the topics and types on the domain.
#include <harness/bus_fixture.hpp>

#include <bus/errors.hpp>
#include <bus/reader.hpp>
#include <bus/untyped.hpp>
#include <bus/writer.hpp>
#include <wire/testing.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

namespace {

using namespace msk::testing;
using msk::wire::MuscleDefinition;

using Untyped = BusPairTest;

/// The CDR bytes `vendor` puts on the wire for `sample` (typed writer -> untyped reader,
/// two participants on a private partition).
template <class T>
std::vector<std::byte> serialize_through_vendor(bus::Vendor vendor, const T& sample) {
  const auto partition = unique_partition();
  const auto qos = bus::qos_for(bus::QosProfile::model);
  bus::Participant pub(test_options(vendor, partition));
  bus::Participant sub(test_options(vendor, partition));
  bus::Writer<T> w(pub, "serialize", qos);
  bus::UntypedReader r(sub, "serialize", bus::type_support<T>().type_name, qos);
  w.write(sample);
  auto got = r.take(kWait);
  if (!got) ADD_FAILURE() << "no serialized sample from " << bus::to_string(vendor);
  return got ? got->cdr : std::vector<std::byte>{};
}

TEST_P(Untyped, RecordedBytesReplayIntoTypedReader) {
  const auto qos = bus::qos_for(bus::QosProfile::model);
  const auto original = msk::wire::testing::make_sample<MuscleDefinition>(4, 6);
  bus::Writer<MuscleDefinition> writer(writer_side(), "model/muscles", qos);
  bus::UntypedReader recorder(reader_side(), "model/muscles", "msk::MuscleDefinition", qos);
  ASSERT_TRUE(writer.wait_for_matched(1, kWait));
  writer.write(original, 42'000'000'000);
  auto rec = recorder.take(kWait);
  ASSERT_TRUE(rec.has_value());
  EXPECT_EQ(rec->info.source_stamp_ns, 42'000'000'000);
  EXPECT_EQ(rec->type_name, "msk::MuscleDefinition");
  ASSERT_GT(rec->cdr.size(), 4u);
  EXPECT_EQ(static_cast<int>(rec->cdr[0]), 0);  // plain CDR encapsulation
  EXPECT_NE(rec->info.writer, bus::WriterGuid{});

  // Replay through the reader side's vendor into a typed reader on the writer side's.
  const auto replay_partition = unique_partition();
  bus::Participant replayer(test_options(GetParam().reader, replay_partition));
  bus::Participant consumer(test_options(GetParam().writer, replay_partition));
  bus::UntypedWriter replay(replayer, "model/muscles", rec->type_name, qos);
  bus::Reader<MuscleDefinition> typed(consumer, "model/muscles", qos);
  ASSERT_TRUE(replay.wait_for_matched(1, kWait));
  replay.write(rec->cdr, rec->info.source_stamp_ns);
  auto back = typed.take(kWait);
  ASSERT_TRUE(back.has_value());
  EXPECT_TRUE(back->data == original);
  EXPECT_EQ(back->info.source_stamp_ns, 42'000'000'000);
}

// try_take_into takes into the caller's buffer where it is large enough (a recorder's
// buffers go round): the same memory holds each sample's own bytes, on either vendor.
TEST_P(Untyped, TakeIntoReusesTheCallersBuffer) {
  const auto qos = bus::keep_all(bus::qos_for(bus::QosProfile::stream));
  bus::Writer<MuscleDefinition> writer(writer_side(), "reuse/muscles", qos);
  bus::UntypedReader reused(reader_side(), "reuse/muscles", "msk::MuscleDefinition", qos);
  bus::UntypedReader fresh(reader_side(), "reuse/muscles", "msk::MuscleDefinition", qos);
  ASSERT_TRUE(writer.wait_for_matched(2, kWait));
  // And the readers' side: a volatile Cyclone reader drops what a Fast DDS writer sends before
  // the reader has matched it (docs/interop.md, "Start-up loss").
  ASSERT_TRUE(reused.wait_for_matched(1, kWait) && fresh.wait_for_matched(1, kWait));
  std::vector<std::byte> buffer;
  buffer.reserve(1 << 20);
  const std::byte* const memory = buffer.data();
  for (uint32_t i = 0; i < 5; ++i) {
    writer.write(msk::wire::testing::make_sample<MuscleDefinition>(i, 2 + 3 * i));
    bus::SampleInfo info;
    ASSERT_TRUE(wait_until([&] { return reused.try_take_into(buffer, info); }, kWait)) << "sample " << i;
    const auto expected = fresh.take(kWait);
    ASSERT_TRUE(expected.has_value()) << "sample " << i;
    EXPECT_EQ(buffer.data(), memory) << "sample " << i;
    EXPECT_TRUE(buffer == expected->cdr) << "sample " << i;
  }
}

TEST_P(Untyped, GarbageBytesAreRejectedAndWriterKeepsWorking) {
  const auto qos = bus::qos_for(bus::QosProfile::model);
  bus::UntypedWriter replay(writer_side(), "model/info", "msk::ModelInfo", qos);
  bus::Reader<msk::wire::ModelInfo> reader(reader_side(), "model/info", qos);
  ASSERT_TRUE(replay.wait_for_matched(1, kWait));
  // A string length pointing far past the end of the buffer.
  const std::vector<std::byte> garbage{std::byte{0},    std::byte{1},    std::byte{0},    std::byte{0},
                                       std::byte{0xff}, std::byte{0xff}, std::byte{0xff}, std::byte{0x7f}};
  EXPECT_THROW(replay.write(garbage, bus::now_ns()), bus::SampleError);
  EXPECT_THROW(replay.write(std::span<const std::byte>(garbage.data(), 2), bus::now_ns()), bus::SampleError);

  // A valid sample still goes through afterwards.
  const auto info = msk::wire::testing::make_sample<msk::wire::ModelInfo>(9);
  const auto bytes = serialize_through_vendor(GetParam().writer, info);
  replay.write(bytes, bus::now_ns());
  auto got = reader.take(kWait);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(got->data == info);
}

TEST_P(Untyped, DiscoveryListsTopicsWithTypes) {
  bus::Writer<msk::wire::RegionPoses> writer(writer_side(), "motion/regions", bus::QosProfile::stream);
  const auto types = reader_side().wait_for_topic("motion/regions", kWait);
  ASSERT_FALSE(types.empty());
  EXPECT_EQ(types.front(), "msk::RegionPoses");
}

TEST(UntypedErrors, UnknownTypeNameIsRejected) {
  for (bus::Vendor v : bus::available_vendors()) {
    bus::Participant p(test_options(v, unique_partition()));
    EXPECT_THROW(bus::UntypedWriter(p, "x", "msk::NoSuchType", bus::qos_for(bus::QosProfile::stream)),
                 bus::TypeMismatchError);
    EXPECT_THROW(bus::UntypedReader(p, "x", "other::Type", bus::qos_for(bus::QosProfile::stream)),
                 bus::TypeMismatchError);
  }
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, Untyped, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
