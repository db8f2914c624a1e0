// Every topic type crosses a process boundary on every vendor pair: this process
// writes on vendor A, msk-wire-echo (another process) on vendor B echoes, and the
// echo is compared with what was sent (A -> B and B -> A in one test).
#include <harness/bus_fixture.hpp>

#include <bus/reader.hpp>
#include <bus/writer.hpp>
#include <process/child_process.hpp>
#include <wire/testing.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

#ifndef MSK_WIRE_ECHO
#error "MSK_WIRE_ECHO must name the msk-wire-echo executable"
#endif

namespace {

using namespace msk::testing;
using msk::process::ChildProcess;
using msk::process::ChildSpec;
using msk::process::ChildStdout;

template <class T>
void echo_one(bus::Participant& participant, uint32_t seed) {
  const std::string name = bus::type_support<T>().type_name;
  SCOPED_TRACE(name);
  bus::Writer<T> writer(participant, topic_for_type("echo_in/", name), bus::QosProfile::model);
  bus::Reader<T> reader(participant, topic_for_type("echo_out/", name), bus::QosProfile::model);
  ASSERT_TRUE(writer.wait_for_matched(1, kWait));
  const T sent = msk::wire::testing::make_sample<T>(seed, 4);
  writer.write(sent);
  auto got = reader.take(kWait);
  ASSERT_TRUE(got.has_value()) << "no echo";
  EXPECT_TRUE(got->data == sent);
}

template <class... T>
void echo_all(bus::Participant& participant) {
  uint32_t seed = 10;
  (echo_one<T>(participant, seed++), ...);
}

using CrossProcess = ::testing::TestWithParam<VendorPair>;

TEST_P(CrossProcess, EveryTypeEchoesThroughAnotherProcess) {
  const auto partition = unique_partition();
  ChildProcess echo(ChildSpec{.program = MSK_WIRE_ECHO,
                              .args = {std::string(bus::to_string(GetParam().reader)), std::to_string(test_domain()),
                                       partition, loopback_config(GetParam().reader)},
                              .out = ChildStdout::capture});
  ASSERT_TRUE(echo.wait_for_line("echo ready", kWait));
  bus::Participant participant(test_options(GetParam().writer, partition));
  echo_all<MSK_WIRE_TOPIC_TYPES>(participant);
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, CrossProcess, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
