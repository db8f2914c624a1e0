// Vendor handles own themselves. A creation refused half-way, by access control after the
// participant, its type and its topic exist, leaves the participant whole and working; a
// participant refused while it is being made throws and leaves nothing; readers created into
// a running stream are whole before their listener runs. The sanitizer build runs this binary
// under LeakSanitizer (tests/leaks), which fails it when any of these paths leaks memory.
#include <harness/bus_fixture.hpp>

#include <bus/errors.hpp>
#include <bus/reader.hpp>
#include <bus/topics.hpp>
#include <bus/untyped.hpp>
#include <bus/writer.hpp>
#include <deploy_security/material.hpp>
#include <security/files.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

namespace {

using namespace msk::testing;
namespace fs = std::filesystem;
namespace ds = msk::deploy_security;

// A deployment whose fusion (which writes status) runs on the pair's writer vendor and whose
// viewer (which reads it and may publish nothing else) on its reader vendor, with its security
// material in a fresh folder.
class Ownership : public ::testing::TestWithParam<VendorPair> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("msk-ownership-" + unique_partition());
    partition_ = unique_partition();
    msk::deploy::Deployment d{.name = "ownership", .domain = test_domain()};
    using msk::deploy::ServiceSpec;
    d.services = {
        ServiceSpec{.name = "fusion", .program = "msk-fusion", .vendor = std::string(bus::to_string(GetParam().writer))},
        ServiceSpec{.name = "viewer", .program = "msk-viewer", .vendor = std::string(bus::to_string(GetParam().reader))}};
    ds::create(d, dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  bus::ParticipantOptions secured(bus::Vendor vendor, const std::string& identity) const {
    auto o = test_options(vendor, partition_);
    o.name = identity;
    o.security = msk::security::files_in(dir_ / identity);
    return o;
  }

  fs::path dir_;
  std::string partition_;
};

msk::wire::ServiceStatus status(uint64_t frames) {
  return msk::wire::ServiceStatus{.service = "fusion", .host = "here", .frames_out = frames};
}

TEST_P(Ownership, AWriterRefusedHalfWayLeavesTheParticipantWorking) {
  bus::Participant viewer(secured(GetParam().reader, "viewer"));
  // The type is registered and the topic made before access control refuses the writer.
  for (int attempt = 0; attempt < 3; ++attempt)
    EXPECT_THROW({ bus::Writer<msk::wire::MeshPart> refused(viewer, "model/meshes", bus::QosProfile::model); },
                 bus::BusError)
        << "attempt " << attempt;
  bus::Participant fusion(secured(GetParam().writer, "fusion"));
  bus::Writer<msk::wire::ServiceStatus> writer(fusion, bus::topics::status, bus::QosProfile::status);
  bus::Reader<msk::wire::ServiceStatus> reader(viewer, bus::topics::status, bus::QosProfile::status);
  ASSERT_TRUE(writer.wait_for_matched(1, kWait) && reader.wait_for_matched(1, kWait));
  // Best effort: written until one arrives.
  std::optional<bus::Received<msk::wire::ServiceStatus>> got;
  ASSERT_TRUE(wait_until(
      [&] { return writer.write(status(7)), (got = reader.take(std::chrono::milliseconds(200))).has_value(); }, kWait));
  EXPECT_EQ(got->data.frames_out, 7u);
}

TEST_P(Ownership, AParticipantRefusedWhileBeingMadeThrowsAndTheNextOneWorks) {
  const auto file = dir_ / "viewer" / "permissions.p7s";
  const auto good = dir_ / "viewer-permissions.p7s";
  fs::copy_file(file, good);
  fs::copy_file(dir_ / "fusion" / "permissions.p7s", file, fs::copy_options::overwrite_existing);
  EXPECT_THROW({ bus::Participant refused(secured(GetParam().reader, "viewer")); }, bus::ConfigError);
  fs::copy_file(good, file, fs::copy_options::overwrite_existing);
  bus::Participant viewer(secured(GetParam().reader, "viewer"));
  bus::Participant fusion(secured(GetParam().writer, "fusion"));
  bus::Writer<msk::wire::ServiceStatus> writer(fusion, bus::topics::status, bus::QosProfile::status);
  bus::Reader<msk::wire::ServiceStatus> reader(viewer, bus::topics::status, bus::QosProfile::status);
  ASSERT_TRUE(writer.wait_for_matched(1, kWait));
  writer.write(status(3));
  EXPECT_TRUE(reader.take(kWait).has_value());
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, Ownership, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

// Readers made, one after another, while a keep-all writer streams into their topic: samples
// arrive while each reader is still being created, and every reader must come up whole and
// take what it gets (a listener run on a half-made reader crashed the recorder).
TEST_P(BusPairTest, ReadersCreatedIntoARunningStreamAreWholeBeforeTheirListenerRuns) {
  // Keep-all readers (a Fast DDS one moves its backlog out of the history from its listener);
  // a keep-last writer, which the readers deleted before it never hold up: a Fast DDS writer
  // may not notice a Cyclone reader deleted inside a participant that lives on.
  const auto qos = bus::keep_all(bus::qos_for(bus::QosProfile::stream));
  bus::Writer<msk::wire::ServiceStatus> writer(writer_side(), "ownership/stream", bus::qos_for(bus::QosProfile::stream));
  std::atomic<bool> stop{false};
  std::atomic<int> write_errors{0};
  std::thread stream([&] {
    for (uint64_t f = 0; !stop; ++f) {
      try {
        writer.write(status(f));
        // Paced by the readers' acknowledgements rather than a sleep: a reader going away
        // only ends the wait early.
        if (f % 16 == 15) writer.wait_for_acknowledgments(std::chrono::milliseconds(200));
      } catch (const bus::BusError& e) {
        if (write_errors++ == 0) ADD_FAILURE() << e.what();
      }
    }
  });
  std::vector<std::byte> cdr;
  int taking = 0;
  for (int i = 0; i < 20; ++i) {
    bus::UntypedReader reader(reader_side(), "ownership/stream", "msk::ServiceStatus", qos);
    bus::SampleInfo info;
    if (reader.wait_for_matched(1, kWait) && wait_until([&] { return reader.try_take_into(cdr, info); }, kWait))
      ++taking;
  }
  stop = true;
  stream.join();
  EXPECT_EQ(taking, 20);
  EXPECT_EQ(write_errors, 0);
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, BusPairTest, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
