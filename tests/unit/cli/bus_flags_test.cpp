// The bus options of every command line: parsed by CLI11 as a main would, then turned into
// the participant's options over the environment's.
#include <cli/bus_flags.hpp>

#include <bus/errors.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace {

// Parses `args` (without the program name) into `flags` as a main's CLI::App would.
void parse(msk::cli::BusFlags& flags, std::vector<std::string> args) {
  CLI::App app{"test"};
  flags.add_to(app);
  std::vector<const char*> argv{"prog"};
  for (const auto& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
}

class BusFlagsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* v : {"MSK_DDS_VENDOR", "MSK_DDS_DOMAIN", "MSK_DDS_CONFIG_DIR"}) unsetenv(v);
  }
  void TearDown() override { SetUp(); }
};

TEST_F(BusFlagsTest, GivenOptionsReachTheParticipant) {
  msk::cli::BusFlags flags;
  parse(flags, {"--vendor", "fastdds", "--domain", "42", "--config", "/etc/x.xml", "--partition", "run7"});
  const auto po = flags.participant("msk-test");
  EXPECT_EQ(po.vendor, bus::Vendor::fastdds);
  EXPECT_EQ(po.domain, 42u);
  EXPECT_EQ(po.config_file, "/etc/x.xml");
  EXPECT_EQ(po.partition, "run7");
  EXPECT_EQ(po.name, "msk-test");
}

TEST_F(BusFlagsTest, NothingGivenIsTheEnvironmentThenTheDefaults) {
  msk::cli::BusFlags flags;
  parse(flags, {});
  auto po = flags.participant("a");
  EXPECT_EQ(po.vendor, bus::Vendor::cyclone);
  EXPECT_EQ(po.domain, 0u);
  EXPECT_TRUE(po.partition.empty());
  setenv("MSK_DDS_VENDOR", "fastdds", 1);
  setenv("MSK_DDS_DOMAIN", "9", 1);
  po = flags.participant("a");
  EXPECT_EQ(po.vendor, bus::Vendor::fastdds);
  EXPECT_EQ(po.domain, 9u);
}

TEST_F(BusFlagsTest, TheCommandLineWinsOverTheEnvironment) {
  setenv("MSK_DDS_VENDOR", "fastdds", 1);
  setenv("MSK_DDS_DOMAIN", "9", 1);
  msk::cli::BusFlags flags;
  parse(flags, {"--vendor", "cyclone", "--domain", "3"});
  const auto po = flags.participant("a");
  EXPECT_EQ(po.vendor, bus::Vendor::cyclone);
  EXPECT_EQ(po.domain, 3u);
}

TEST_F(BusFlagsTest, AnUnknownVendorIsAConfigErrorNamingIt) {
  msk::cli::BusFlags flags;
  parse(flags, {"--vendor", "opendds"});
  try {
    (void)flags.participant("a");
    FAIL() << "no ConfigError";
  } catch (const bus::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("opendds"), std::string::npos) << e.what();
  }
}

TEST_F(BusFlagsTest, ADomainThatIsNotANumberIsRefusedByTheParser) {
  msk::cli::BusFlags flags;
  EXPECT_THROW(parse(flags, {"--domain", "x"}), CLI::ParseError);
}

}  // namespace
