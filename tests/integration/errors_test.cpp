// Bad configuration and mismatched types give clear errors, never a crash.
#include <harness/bus_fixture.hpp>

#include <bus/errors.hpp>
#include <bus/reader.hpp>
#include <bus/writer.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace {

using namespace msk::testing;

TEST(Vendor, UnknownNameIsAConfigError) {
  EXPECT_EQ(bus::parse_vendor("cyclone"), bus::Vendor::cyclone);
  EXPECT_EQ(bus::parse_vendor("fastdds"), bus::Vendor::fastdds);
  try {
    bus::parse_vendor("opendds");
    FAIL() << "no exception";
  } catch (const bus::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("opendds"), std::string::npos);
  }
}

TEST(Vendor, EnvironmentVariableIsChecked) {
  ::setenv("MSK_DDS_VENDOR", "rti", 1);
  EXPECT_THROW(bus::vendor_from_environment(), bus::ConfigError);
  ::setenv("MSK_DDS_VENDOR", "fastdds", 1);
  EXPECT_EQ(bus::vendor_from_environment(), bus::Vendor::fastdds);
  ::setenv("MSK_DDS_DOMAIN", "999", 1);
  EXPECT_THROW(bus::options_from_environment(), bus::ConfigError);
  ::unsetenv("MSK_DDS_DOMAIN");
  ::unsetenv("MSK_DDS_VENDOR");
  EXPECT_EQ(bus::vendor_from_environment(bus::Vendor::cyclone), bus::Vendor::cyclone);
}

class ConfigErrors : public ::testing::TestWithParam<bus::Vendor> {};

TEST_P(ConfigErrors, UnreadableConfigFileNamesTheFile) {
  auto opts = test_options(GetParam(), unique_partition());
  opts.config_file = "/nonexistent/msk/config.xml";
  try {
    bus::Participant p(opts);
    FAIL() << "no exception";
  } catch (const bus::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/msk/config.xml"), std::string::npos) << e.what();
  }
}

TEST_P(ConfigErrors, MalformedConfigFileIsAConfigError) {
  const auto path = std::filesystem::temp_directory_path() / ("msk-bad-config-" + unique_partition() + ".xml");
  std::ofstream(path) << "<CycloneDDS><Domain><General><Nonsense>1</General></dds>";
  auto opts = test_options(GetParam(), unique_partition());
  opts.config_file = path.string();
  opts.domain = (opts.domain + 17) % 200;  // a Cyclone domain is configured once per process
  EXPECT_THROW(bus::Participant p(opts), bus::ConfigError);
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(BothVendors, ConfigErrors, ::testing::ValuesIn(bus::available_vendors()),
                         [](const auto& info) { return std::string(bus::to_string(info.param)); });

using TypeMismatch = BusPairTest;

TEST_P(TypeMismatch, SameTopicDifferentTypeIsReported) {
  bus::Writer<msk::wire::MeshPart> writer(writer_side(), "shared/topic", bus::QosProfile::model);
  ASSERT_FALSE(reader_side().wait_for_topic("shared/topic", kWait).empty());
  try {
    bus::Reader<msk::wire::MarkerFrame> reader(reader_side(), "shared/topic", bus::QosProfile::stream);
    FAIL() << "no exception";
  } catch (const bus::TypeMismatchError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("msk::MeshPart"), std::string::npos) << what;
    EXPECT_NE(what.find("msk::MarkerFrame"), std::string::npos) << what;
  }
  // The participant is still usable.
  bus::Reader<msk::wire::MeshPart> ok(reader_side(), "shared/topic", bus::QosProfile::model);
  EXPECT_TRUE(ok.wait_for_matched(1, kWait));
}

TEST_P(TypeMismatch, OverlongKeyIsRejectedBeforeTheWire) {
  bus::Writer<msk::wire::MarkerFrame> writer(writer_side(), "motion/markers", bus::QosProfile::stream);
  msk::wire::MarkerFrame frame{.subject = std::string(300, 's')};
  EXPECT_THROW(writer.write(frame), bus::SampleError);
  frame.subject = std::string(255, 's');
  EXPECT_NO_THROW(writer.write(frame));
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, TypeMismatch, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
