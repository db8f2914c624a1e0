// The node runtime's status on the bus, across vendors: a StatusPublisher on the writer side
// (a manual clock paces it), a monitor's reader on the reader side. Changes of state go out
// at once, repeats once a period, a degraded state is held for a period, stop() is final,
// every sample carries the instance name, the host and the process id, and systemd is told
// of readiness through $NOTIFY_SOCKET.
#include <harness/bus_fixture.hpp>

#include <runtime/status.hpp>

#include <bus/reader.hpp>
#include <bus/topics.hpp>

#include <gtest/gtest.h>

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <optional>

namespace {

using namespace msk::testing;
using namespace std::chrono_literals;
using msk::runtime::State;
using msk::runtime::StatusPublisher;
namespace wire = msk::wire;

using RuntimeStatusOnBus = BusPairTest;

struct Monitor {
  explicit Monitor(const bus::Participant& p) : reader(p, bus::topics::status, bus::QosProfile::status) {}
  // The next sample of `service`, if one arrives within the wait.
  std::optional<wire::ServiceStatus> next(const std::string& service, std::chrono::milliseconds wait = kWait) {
    std::optional<wire::ServiceStatus> got;
    wait_until(
        [&] {
          while (auto s = reader.try_take())
            if (s->data.service == service) got = s->data;
          return got.has_value();
        },
        wait);
    return got;
  }
  bus::Reader<wire::ServiceStatus> reader;
};

TEST_P(RuntimeStatusOnBus, StatesGoOutOnChangeAndRepeatsOncePerPeriod) {
  std::chrono::steady_clock::time_point now{};
  Monitor monitor(reader_side());
  StatusPublisher status(writer_side(), "fusion", 1s, [&] { return now; });
  ASSERT_TRUE(wait_until([&] { return monitor.reader.matched() > 0; }, kWait));
  // Best effort: keep publishing the first state until the reader has it (discovery).
  std::optional<wire::ServiceStatus> first;
  wait_until(
      [&] {
        return status.publish({.message = "waiting for a model"}), (first = monitor.next("fusion", 200ms)).has_value();
      },
      kWait);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->state, wire::ServiceState::SERVICE_STARTING);
  EXPECT_EQ(first->pid, static_cast<int32_t>(getpid()));
  EXPECT_EQ(first->host, bus::host_name());
  // The same report again within the period is not published; a new state is, at once.
  EXPECT_FALSE(status.update({.message = "waiting for a model"}));
  EXPECT_TRUE(status.update({.state = State::ready, .frames_out = 5, .message = "fusing"}));
  const auto ready = monitor.next("fusion");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->state, wire::ServiceState::SERVICE_READY);
  EXPECT_EQ(ready->frames_out, 5u);
  EXPECT_FALSE(status.update({.state = State::ready, .frames_out = 6, .message = "fusing"}));
  now += 1001ms;
  EXPECT_TRUE(status.update({.state = State::ready, .frames_out = 7, .message = "fusing"}));
  const auto repeated = monitor.next("fusion");
  ASSERT_TRUE(repeated);
  EXPECT_EQ(repeated->frames_out, 7u);
}

TEST_P(RuntimeStatusOnBus, DegradedIsHeldForAPeriodAndStopIsFinal) {
  std::chrono::steady_clock::time_point now{};
  StatusPublisher status(writer_side(), "wrapping", 1s, [&] { return now; });
  EXPECT_TRUE(status.update({.state = State::ready, .message = "running"}));
  EXPECT_TRUE(status.update({.state = State::degraded, .bad_samples = 1, .message = "sample 3: bad"}));
  now += 500ms;
  EXPECT_FALSE(status.update({.state = State::ready, .message = "running"}));  // held
  EXPECT_EQ(status.last()->state, State::degraded);
  now += 600ms;
  EXPECT_TRUE(status.update({.state = State::ready, .message = "running"}));
  EXPECT_EQ(status.last()->state, State::ready);
  Monitor monitor(reader_side());
  ASSERT_TRUE(wait_until([&] { return monitor.reader.matched() > 0; }, kWait));
  std::optional<wire::ServiceStatus> stopping;
  wait_until([&] { return status.stop(), (stopping = monitor.next("wrapping", 200ms)).has_value(); }, kWait);
  ASSERT_TRUE(stopping);
  EXPECT_EQ(stopping->state, wire::ServiceState::SERVICE_STOPPING);
  EXPECT_TRUE(status.update({.state = State::ready, .message = "later"}));  // a new message...
  EXPECT_EQ(status.last()->state, State::stopping);                         // ...but still stopping
}

// Figures alone do not publish within the period; stopping publishes the newest report given,
// so the final counters and figures reach the bus.
TEST_P(RuntimeStatusOnBus, StoppingPublishesTheNewestFiguresAndCounters) {
  std::chrono::steady_clock::time_point now{};
  StatusPublisher status(writer_side(), "fusion", 1s, [&] { return now; });
  Monitor monitor(reader_side());
  ASSERT_TRUE(wait_until([&] { return monitor.reader.matched() > 0; }, kWait));
  EXPECT_TRUE(status.update({.state = State::ready, .frames_out = 1, .message = "fusing"}));
  EXPECT_FALSE(status.update({.state = State::ready,
                              .frames_out = 151,
                              .message = "fusing",
                              .last_frame = 150,
                              .figures = {{"marker_error_rms", 0.0215, "m"}, {"markers_used", 39, ""}}}));
  std::optional<wire::ServiceStatus> stopping;
  wait_until(
      [&] {
        status.stop();
        for (auto s = monitor.next("fusion", 200ms); s; s = monitor.next("fusion", 50ms))
          if (s->state == wire::ServiceState::SERVICE_STOPPING) stopping = s;
        return stopping.has_value();
      },
      kWait);
  ASSERT_TRUE(stopping);
  EXPECT_EQ(stopping->frames_out, 151u);
  EXPECT_EQ(stopping->last_frame, 150u);
  ASSERT_EQ(stopping->figures.size(), 2u);
  EXPECT_EQ(stopping->figures[0].name, "marker_error_rms");
  EXPECT_DOUBLE_EQ(stopping->figures[0].value, 0.0215);
  EXPECT_EQ(stopping->figures[0].unit, "m");
  EXPECT_EQ(stopping->figures[1].name, "markers_used");
}

TEST_P(RuntimeStatusOnBus, ASupervisorNamesTheInstanceAndTheHost) {
  ::setenv("MSK_SERVICE_NAME", "wrapping-2", 1);
  ::setenv("MSK_HOST_NAME", "host-b", 1);
  StatusPublisher status(writer_side(), "wrapping");
  ::unsetenv("MSK_SERVICE_NAME");
  ::unsetenv("MSK_HOST_NAME");
  EXPECT_EQ(status.service(), "wrapping-2");
  EXPECT_EQ(status.host(), "host-b");
  Monitor monitor(reader_side());
  ASSERT_TRUE(wait_until([&] { return monitor.reader.matched() > 0; }, kWait));
  std::optional<wire::ServiceStatus> got;
  wait_until(
      [&] { return status.publish({.state = State::ready}), (got = monitor.next("wrapping-2", 200ms)).has_value(); },
      kWait);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->host, "host-b");
}

// systemd's readiness protocol: with $NOTIFY_SOCKET set, the first ready (or degraded) status
// sends "READY=1" to that datagram socket and stop() sends "STOPPING=1", as a Type=notify
// unit expects; the socket here stands in for systemd's.
TEST_P(RuntimeStatusOnBus, TellsSystemdWhenReadyAndWhenStopping) {
  const std::string path = "/tmp/msk-notify-" + std::to_string(getpid()) + "-" + GetParam().name();
  ::unlink(path.c_str());
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::snprintf(address.sun_path, sizeof address.sun_path, "%s", path.c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  auto next_datagram = [&] {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 5000) != 1) return std::string("(nothing)");
    char buf[256];
    const auto n = ::recv(fd, buf, sizeof buf, 0);
    return std::string(buf, n > 0 ? static_cast<size_t>(n) : 0);
  };
  ::setenv("NOTIFY_SOCKET", path.c_str(), 1);
  {
    StatusPublisher status(writer_side(), "fibres");
    status.update({.state = State::starting, .message = "decomposing"});
    status.update({.state = State::ready, .message = "3 of 3 muscles decomposed"});
    EXPECT_EQ(next_datagram(), "READY=1");  // once, not for the starting state before it
    status.update({.state = State::degraded, .message = "a bad sample"});
    status.stop();
    EXPECT_EQ(next_datagram(), "STOPPING=1");
  }
  ::unsetenv("NOTIFY_SOCKET");
  ::close(fd);
  ::unlink(path.c_str());
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, RuntimeStatusOnBus, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
