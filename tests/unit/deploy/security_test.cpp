// A deployment's security section and the programs' topic table its permissions come from.
#include <deploy/deployment.hpp>
#include <deploy/programs.hpp>
#include <deploy/systemd.hpp>

#include <gtest/gtest.h>

#include <algorithm>

namespace {

using msk::deploy::parse_deployment;
using msk::deploy::topic_access;

constexpr const char* kSecured = R"(
name: "lab"
domain: 7
security { dir: "sec" }
service { name: "scaling" program: "msk-scaling" }
service { name: "fusion" program: "msk-fusion" vendor: "fastdds" }
service { name: "wrapping" program: "msk-wrapping" replicas { shards: 2 } }
service { name: "viewer" program: "msk-viewer" port: 8080 }
service { name: "recorder" program: "msk-bag" args: ["record"] }
service { name: "player" program: "msk-bag" args: ["play", "x.mcap"] }
)";

bool has(const std::vector<std::string>& list, const std::string& topic) {
  return std::find(list.begin(), list.end(), topic) != list.end();
}

const msk::deploy::ServiceSpec& service(const msk::deploy::Deployment& d, const std::string& name) {
  const auto* s = d.find_service(name);
  if (s == nullptr) throw std::runtime_error("no service " + name);
  return *s;
}

TEST(DeploymentSecurity, EveryServiceGetsItsIdentityFolder) {
  const auto d = parse_deployment(kSecured, "/etc/msk/deploy/lab.textproto", {.check_files = false});
  EXPECT_EQ(d.security_dir, "/etc/msk/deploy/sec");
  const auto env = msk::deploy::service_environment(d, service(d, "wrapping-2"));
  EXPECT_TRUE(has(env, "MSK_DDS_SECURITY=/etc/msk/deploy/sec/wrapping-2"));
  // The exported units carry it too, under the prefix they are exported for.
  const auto exported = parse_deployment(kSecured, "/work/lab.textproto",
                                         {.check_files = false, .deploy_dir_as = "/usr/share/msk/deploy"});
  std::string unit;
  for (const auto& u : msk::deploy::systemd_units(exported, {.host = service(exported, "fusion").host, .prefix = "/usr"}))
    if (u.name == "msk-lab-fusion.service") unit = u.text;
  EXPECT_NE(unit.find("Environment=MSK_DDS_SECURITY=/usr/share/msk/deploy/sec/fusion"), std::string::npos) << unit;
}

TEST(DeploymentSecurity, AnUnsecuredDeploymentSetsNoIdentity) {
  const auto d = parse_deployment(R"(service { name: "fusion" program: "msk-fusion" })", "/x/l.textproto",
                                  {.check_files = false});
  for (const auto& e : msk::deploy::service_environment(d, d.services[0])) EXPECT_FALSE(e.starts_with("MSK_DDS_SECURITY"));
}

TEST(DeploymentSecurity, TheLauncherSetsTheIdentityNotTheArguments) {
  try {
    parse_deployment(R"(service { name: "fusion" program: "msk-fusion" args: ["--security", "x"] })", "/x/l.textproto",
                     {.check_files = false});
    FAIL() << "--security in a service's arguments was accepted";
  } catch (const msk::deploy::DeploymentError& e) {
    EXPECT_NE(std::string(e.what()).find("--security"), std::string::npos) << e.what();
  }
}

TEST(DeploymentSecurity, EachServiceMayReadAndWriteOnlyWhatItsProgramDoes) {
  const auto d = parse_deployment(kSecured, "/x/lab.textproto", {.check_files = false});
  const auto fusion = topic_access(d, service(d, "fusion"));
  EXPECT_FALSE(has(fusion.publish, "model/*"));
  EXPECT_TRUE(has(fusion.publish, "motion/regions"));
  EXPECT_TRUE(has(fusion.subscribe, "motion/markers"));
  const auto viewer = topic_access(d, service(d, "viewer"));
  // What its stream readers have matched, for the writers that wait for it (fusion reads it).
  EXPECT_EQ(viewer.publish, (std::vector<std::string>{"status/services", "status/matches"}));
  EXPECT_TRUE(has(fusion.subscribe, "status/matches"));
  const auto scaling = topic_access(d, service(d, "scaling"));
  EXPECT_TRUE(has(scaling.publish, "model/*"));
  EXPECT_FALSE(has(scaling.publish, "status/matches"));
  const auto monitor = msk::deploy::monitor_access();
  EXPECT_TRUE(monitor.publish.empty());
  EXPECT_EQ(monitor.subscribe, std::vector<std::string>{"status/*"});
}

TEST(DeploymentSecurity, TheRecorderReadsWhatTheServicesWriteAndThePlayerWritesWhatTheyRead) {
  const auto d = parse_deployment(kSecured, "/x/lab.textproto", {.check_files = false});
  const auto recorder = topic_access(d, service(d, "recorder"));
  for (const char* t : {"model/*", "motion/regions", "muscle/mesh", "status/services"}) EXPECT_TRUE(has(recorder.subscribe, t)) << t;
  EXPECT_EQ(recorder.publish, (std::vector<std::string>{"status/services", "status/matches"}));
  const auto player = topic_access(d, service(d, "player"));
  for (const char* t : {"model/*", "motion/markers", "motion/regions"}) EXPECT_TRUE(has(player.publish, t)) << t;
  EXPECT_FALSE(has(player.publish, "status/failover"));
  EXPECT_FALSE(has(player.publish, "status/matches"));
}

}  // namespace
