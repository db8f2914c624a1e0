// The supervisor's decisions on a manual clock: start order by readiness, the restart policy
// with its growing delay and its limit, finite services, the ready timeout, stopping.
#include <launch/supervisor.hpp>

#include <deploy/deployment.hpp>

#include <gtest/gtest.h>

namespace {

using msk::launch::Decision;
using msk::launch::ProcessState;
using msk::launch::Supervisor;
using namespace std::chrono_literals;

// Host "here" is the supervisor's; "remote" waits for a service on another host.
const char* kDeployment = R"(
name: "t"
host { name: "here" }
host { name: "other" }
service { name: "scaling" program: "msk-scaling" host: "here"
          restart { policy: ON_FAILURE max_restarts: 2 backoff_s: 1 } }
service { name: "fusion" program: "msk-fusion" host: "here" after: "scaling" restart { policy: ON_FAILURE }
          ready_timeout_s: 10 }
service { name: "source" program: "msk-motion-source" host: "here" after: "fusion" finite: true }
service { name: "remote" program: "msk-wrapping" host: "here" after: "elsewhere" }
service { name: "elsewhere" program: "msk-fibres" host: "other" }
)";

struct Fixture : ::testing::Test {
  Fixture() {
    deployment = msk::deploy::parse_deployment(kDeployment, "/tmp/t.textproto", {.check_files = false});
    supervisor.emplace(deployment.services_on("here"), [this] { return now; });
  }
  std::vector<size_t> starts(std::function<bool(const std::string&)> up = {}) {
    std::vector<size_t> out;
    for (const auto& d : supervisor->decide(up))
      if (d.kind == Decision::Kind::start) out.push_back(d.service);
    return out;
  }
  size_t at(const std::string& name) const { return supervisor->index_of(name); }
  const msk::launch::Supervised& get(const std::string& name) const { return supervisor->services()[at(name)]; }

  msk::deploy::Deployment deployment;
  msk::launch::TimePoint now{};
  std::optional<Supervisor> supervisor;
};

TEST_F(Fixture, ServicesStartOnceWhatTheyWaitForIsUp) {
  EXPECT_EQ(starts(), std::vector<size_t>{at("scaling")});
  supervisor->started(at("scaling"), 100);
  EXPECT_TRUE(starts().empty());  // fusion waits until scaling is ready, not merely started
  supervisor->became_up(at("scaling"));
  EXPECT_EQ(get("scaling").state, ProcessState::ready);
  EXPECT_EQ(starts(), std::vector<size_t>{at("fusion")});
  supervisor->started(at("fusion"), 101);
  supervisor->became_up(at("fusion"));
  EXPECT_EQ(starts(), std::vector<size_t>{at("source")});
  // The remote dependency: up only when the bus says so.
  const auto without_remote = starts();
  EXPECT_EQ(std::count(without_remote.begin(), without_remote.end(), at("remote")), 0);
  const auto with_remote = starts([](const std::string& n) { return n == "elsewhere"; });
  EXPECT_NE(std::find(with_remote.begin(), with_remote.end(), at("remote")), with_remote.end());
}

TEST_F(Fixture, AFailureIsRestartedAfterAGrowingDelayUntilTheLimit) {
  const auto s = at("scaling");
  starts();
  supervisor->started(s, 100);
  supervisor->became_up(s);
  supervisor->exited(s, 137);  // SIGKILL
  EXPECT_EQ(get("scaling").state, ProcessState::backoff);
  EXPECT_EQ(get("scaling").last_exit, 137);
  EXPECT_NE(get("scaling").message.find("killed by signal 9"), std::string::npos);
  now += 900ms;
  EXPECT_TRUE(starts().empty());
  now += 200ms;
  EXPECT_EQ(starts(), std::vector<size_t>{s});
  supervisor->started(s, 200);
  EXPECT_EQ(get("scaling").restarts, 1u);
  supervisor->exited(s, 1);
  now += 1500ms;  // the second delay is 2 s
  EXPECT_TRUE(starts().empty());
  now += 600ms;
  EXPECT_EQ(starts(), std::vector<size_t>{s});
  supervisor->started(s, 300);
  EXPECT_EQ(get("scaling").restarts, 2u);
  supervisor->exited(s, 1);
  EXPECT_EQ(get("scaling").state, ProcessState::failed);
  EXPECT_NE(get("scaling").message.find("no restart left (2 of 2 done)"), std::string::npos);
  EXPECT_EQ(supervisor->failed(), std::vector<std::string>{"scaling"});
}

TEST_F(Fixture, AFiniteServiceThatEndsWellIsDoneAndACleanExitIsNotRestartedOnFailure) {
  supervisor->started(at("scaling"), 1), supervisor->became_up(at("scaling"));
  supervisor->started(at("fusion"), 2), supervisor->became_up(at("fusion"));
  supervisor->started(at("source"), 3);
  supervisor->exited(at("source"), 0);
  EXPECT_EQ(get("source").state, ProcessState::done);
  supervisor->exited(at("fusion"), 0);
  EXPECT_EQ(get("fusion").state, ProcessState::done);
  EXPECT_TRUE(supervisor->failed().empty());
}

TEST_F(Fixture, AServiceThatDoesNotBecomeReadyIsStopped) {
  supervisor->started(at("scaling"), 1), supervisor->became_up(at("scaling"));
  supervisor->started(at("fusion"), 2);
  now += 9s;
  EXPECT_TRUE(supervisor->decide().empty() || supervisor->decide().front().kind == Decision::Kind::start);
  now += 2s;
  const auto d = supervisor->decide();
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d.front().kind, Decision::Kind::stop);
  EXPECT_EQ(d.front().service, at("fusion"));
  EXPECT_NE(d.front().reason.find("not ready after 10 s"), std::string::npos);
  // Stopped for it, the service exits 0 (a clean SIGTERM): still a failure, restarted.
  supervisor->timed_out(at("fusion"));
  supervisor->exited(at("fusion"), 0);
  EXPECT_EQ(get("fusion").state, ProcessState::backoff);
  EXPECT_NE(get("fusion").message.find("not ready after 10 s, stopped"), std::string::npos);
}

TEST_F(Fixture, StoppingGoesInReverseStartOrderAndEndsTheSupervision) {
  supervisor->started(at("scaling"), 1), supervisor->became_up(at("scaling"));
  supervisor->started(at("fusion"), 2), supervisor->became_up(at("fusion"));
  supervisor->started(at("source"), 3);
  EXPECT_FALSE(supervisor->finished());
  const auto order = supervisor->stop_all();
  EXPECT_EQ(order, (std::vector<size_t>{at("source"), at("fusion"), at("scaling")}));
  EXPECT_TRUE(supervisor->decide().empty());
  for (const auto i : order) supervisor->exited(i, 143);
  EXPECT_EQ(get("fusion").state, ProcessState::stopped);
  EXPECT_TRUE(supervisor->finished());
  EXPECT_TRUE(supervisor->failed().empty());
}

TEST_F(Fixture, AProgramThatCannotStartCountsAsAFailedStart) {
  supervisor->start_failed(at("scaling"), "program 'msk-scaling' not found");
  EXPECT_EQ(get("scaling").state, ProcessState::backoff);
  EXPECT_NE(get("scaling").message.find("cannot start"), std::string::npos);
}

}  // namespace
