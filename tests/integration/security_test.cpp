// DDS Security on the bus, every vendor pair (the writer in this process, the reader side in
// msk-secure-peer processes): a deployment's material from
// msk-security's library (CAs, one identity per service, governance, permissions from the
// programs' topic table), participants secured with it, and outsiders that must get nothing.
#include <harness/bus_fixture.hpp>

#include <bus/errors.hpp>
#include <bus/reader.hpp>
#include <bus/topics.hpp>
#include <bus/writer.hpp>
#include <deploy_security/material.hpp>
#include <security/files.hpp>
#include <security/pki.hpp>
#include <wire/types.hpp>

#include <process/child_process.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

namespace {

using namespace msk::testing;
namespace fs = std::filesystem;
namespace ds = msk::deploy_security;
using std::chrono::milliseconds;

// A deployment of fusion (on the writer's vendor) and wrapping and the viewer (on the
// reader's), with its whole security material in a fresh folder.
class Secured : public ::testing::TestWithParam<VendorPair> {
 protected:
  void SetUp() override {
    const auto& pair = GetParam();
    dir_ = fs::temp_directory_path() / ("msk-security-" + unique_partition());
    partition_ = unique_partition();
    deployment_ = {.name = "secured", .domain = test_domain()};
    using msk::deploy::ServiceSpec;
    deployment_.services = {ServiceSpec{.name = "fusion", .program = "msk-fusion", .vendor = std::string(bus::to_string(pair.writer))},
                            ServiceSpec{.name = "wrapping", .program = "msk-wrapping", .vendor = std::string(bus::to_string(pair.reader))},
                            ServiceSpec{.name = "viewer", .program = "msk-viewer", .vendor = std::string(bus::to_string(pair.reader))}};
    ds::create(deployment_, dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Options of the participant of `identity` (empty: unsecured) on `vendor`.
  bus::ParticipantOptions options(bus::Vendor vendor, const std::string& identity) const {
    auto o = test_options(vendor, partition_);
    o.name = identity.empty() ? "outsider" : identity;
    if (!identity.empty()) o.security = msk::security::files_in(dir_ / identity);
    return o;
  }
  // msk-secure-peer on `vendor` with `identity` (empty: unsecured) doing `what` on `topic`.
  msk::process::ChildProcess peer(bus::Vendor vendor, const std::string& identity, const std::string& what,
                                  const std::string& topic) const {
    std::vector<std::string> env;
    if (!identity.empty()) env.push_back("MSK_DDS_SECURITY=" + (dir_ / identity).string());
    return msk::process::ChildProcess(
        {.program = MSK_SECURE_PEER,
         .args = {std::string(bus::to_string(vendor)), std::to_string(test_domain()), partition_, loopback_config(vendor),
                  what, topic},
         .env = env,
         .out = msk::process::ChildStdout::capture});
  }
  void add(const std::string& name, const std::string& role, bus::Vendor vendor) {
    ds::issue(deployment_, dir_, ds::identity_as(deployment_, name, role, std::string(bus::to_string(vendor))));
  }

  fs::path dir_;
  std::string partition_;
  msk::deploy::Deployment deployment_;
};

msk::wire::RegionPoses poses(uint32_t frame) {
  msk::wire::RegionPoses p{.subject = "patient-x"};
  p.header.frame_index = frame;
  return p;
}

// Writes one frame (write_one(frame)) each time `peer` has printed no line holding `needle`
// for 5 ms; true once it has, false after kWait.
bool write_until_line(msk::process::ChildProcess& peer, const std::string& needle,
                      const std::function<void(uint32_t)>& write_one) {
  const auto deadline = std::chrono::steady_clock::now() + kWait;
  for (uint32_t frame = 0; std::chrono::steady_clock::now() < deadline; ++frame) {
    write_one(frame);
    if (peer.wait_for_line(needle, milliseconds(5))) return true;
  }
  return false;
}

TEST_P(Secured, AnUnauthenticatedParticipantDiscoversNoTopicAndReceivesNothing) {
  bus::Participant fusion(options(GetParam().writer, "fusion"));
  bus::Writer<msk::wire::RegionPoses> writer(fusion, bus::topics::regions, bus::QosProfile::stream);
  auto wrapping = peer(GetParam().reader, "wrapping", "read", bus::topics::regions);
  auto outsider = peer(GetParam().reader, "", "read", bus::topics::regions);
  ASSERT_TRUE(wrapping.wait_for_line("ready", kWait));
  ASSERT_TRUE(outsider.wait_for_line("ready", kWait));
  ASSERT_TRUE(write_until_line(wrapping, "sample 20", [&](uint32_t f) { writer.write(poses(f)); }))
      << "the secured pair never exchanged 20 frames";
  outsider.terminate();
  const auto end = outsider.wait_for_line("end", kWait);
  ASSERT_TRUE(end.has_value());
  EXPECT_EQ(*end, "end received=0 writers=0 topics=");
}

TEST_P(Secured, AStatusOnlyIdentityReadsStatusAndIsRefusedMuscleSurfaces) {
  add("status-only", "monitor", GetParam().reader);
  bus::Participant fusion(options(GetParam().writer, "fusion"));
  bus::Writer<msk::wire::ServiceStatus> writer(fusion, bus::topics::status, bus::QosProfile::status);
  auto monitor = peer(GetParam().reader, "status-only", "read", bus::topics::status);
  ASSERT_TRUE(monitor.wait_for_line("ready", kWait));
  // A status as fusion writes it while it fuses: a message and its figures.
  ASSERT_TRUE(write_until_line(monitor, "sample 1", [&](uint32_t f) {
      writer.write(msk::wire::ServiceStatus{
          .service = "fusion",
          .host = "here",
          .frames_out = f,
          .message = "fusing 'phantom' (8 markers) onto 'phantom' revision 2 by inverse kinematics",
          .figures = {{.name = "markers_used", .value = 8, .unit = ""}, {.name = "marker_error_rms", .value = 0.02, .unit = "m"}}});
  })) << "the status-only identity received no status";
  auto meshes = peer(GetParam().reader, "status-only", "create-reader", bus::topics::meshes);
  const auto line = meshes.wait_for_line("result: ", kWait);
  ASSERT_TRUE(line.has_value());
  EXPECT_NE(line->find("result: refused: "), std::string::npos) << *line;
  EXPECT_NE(line->find(bus::topics::meshes), std::string::npos) << *line;
}

TEST_P(Secured, TheViewersIdentityCannotPublishTheModel) {
  bus::Participant viewer(options(GetParam().writer, "viewer"));
  try {
    bus::Writer<msk::wire::MeshPart> meshes(viewer, "model/meshes", bus::QosProfile::model);
    FAIL() << "the viewer's identity made a writer of model/meshes";
  } catch (const bus::BusError& e) {
    EXPECT_NE(std::string(e.what()).find("model/meshes"), std::string::npos) << e.what();
  }
}

TEST_P(Secured, ARotatedIdentityStillTalksToTheOthers) {
  const auto cert = dir_ / "wrapping" / "cert.pem";
  const auto old_serial = msk::security::Certificate::read_pem(cert).serial();
  std::ifstream fusion_cert(dir_ / "fusion" / "cert.pem");
  const std::string fusion_before{std::istreambuf_iterator<char>(fusion_cert), {}};
  ds::issue(deployment_, dir_, ds::find_identity(deployment_, "wrapping"));
  EXPECT_NE(msk::security::Certificate::read_pem(cert).serial(), old_serial);
  std::ifstream fusion_after(dir_ / "fusion" / "cert.pem");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(fusion_after), {}), fusion_before);
  bus::Participant fusion(options(GetParam().writer, "fusion"));
  bus::Writer<msk::wire::RegionPoses> writer(fusion, bus::topics::regions, bus::QosProfile::stream);
  auto wrapping = peer(GetParam().reader, "wrapping", "read", bus::topics::regions);
  ASSERT_TRUE(wrapping.wait_for_line("ready", kWait));
  EXPECT_TRUE(write_until_line(wrapping, "sample 1", [&](uint32_t f) { writer.write(poses(f)); }))
      << "the rotated identity received nothing";
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, Secured, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

// A misconfigured identity is an error at start naming the file, on each vendor.
class Misconfigured : public Secured {};

void expect_refused(const bus::ParticipantOptions& o, const fs::path& file, const std::string& words) {
  try {
    bus::Participant p(o);
    FAIL() << "a participant was made with a bad " << file;
  } catch (const bus::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what;
  }
}

TEST_P(Misconfigured, AMissingCertificateIsNamed) {
  fs::remove(dir_ / "fusion" / "cert.pem");
  expect_refused(options(GetParam().writer, "fusion"), dir_ / "fusion" / "cert.pem", "not found");
}

TEST_P(Misconfigured, PermissionsOfAnotherIdentityAreNamed) {
  fs::copy_file(dir_ / "wrapping" / "permissions.p7s", dir_ / "fusion" / "permissions.p7s",
                fs::copy_options::overwrite_existing);
  expect_refused(options(GetParam().writer, "fusion"), dir_ / "fusion" / "permissions.p7s", "no grant");
}

TEST_P(Misconfigured, ATamperedGovernanceIsNamed) {
  const auto file = dir_ / "fusion" / "governance.p7s";
  std::ifstream in(file);
  std::string text{std::istreambuf_iterator<char>(in), {}};
  const auto at = text.find("<allow_unauthenticated_participants>false");
  ASSERT_NE(at, std::string::npos);
  text.replace(at + 36, 5, "true ");
  std::ofstream(file, std::ios::trunc) << text;
  expect_refused(options(GetParam().writer, "fusion"), file, "does not verify");
}

INSTANTIATE_TEST_SUITE_P(BothVendors, Misconfigured,
                         ::testing::Values(VendorPair{bus::Vendor::cyclone, bus::Vendor::cyclone},
                                           VendorPair{bus::Vendor::fastdds, bus::Vendor::fastdds}),
                         vendor_pair_name);

}  // namespace
