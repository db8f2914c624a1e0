// The deployment file: the shipped deployments are valid, every fault of the corpus of bad
// files is reported with its line, and the parts the launcher relies on (start order,
// ${...} expansion, the environment, systemd units) come out as the file says.
#include <deploy/deployment.hpp>
#include <deploy/systemd.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using msk::deploy::DeploymentError;
using msk::deploy::parse_deployment;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Deployment, TheShippedDeploymentsAreValid) {
  for (const char* name : {"demo.textproto", "demo-real-data.textproto"}) {
    const auto d = msk::deploy::read_deployment(fs::path(MSK_SOURCE_DIR) / "deploy" / name, {.data_root = "/data"});
    EXPECT_FALSE(d.services.empty()) << name;
    ASSERT_NE(d.find_service("source"), nullptr) << name;
    EXPECT_TRUE(d.find_service("source")->finite);
    // The source comes after everything it waits for.
    const auto& last = d.services.back();
    EXPECT_EQ(last.name, "source") << name;
  }
}

TEST(Deployment, EveryBadFileOfTheCorpusIsReportedWithItsLine) {
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(MSK_TEST_CORPUS_DIR)) {
    const auto text = read(entry.path());
    std::smatch line, expect;
    ASSERT_TRUE(std::regex_search(text, line, std::regex("# expect-line: (\\d+)"))) << entry.path();
    ASSERT_TRUE(std::regex_search(text, expect, std::regex("# expect: (.*)"))) << entry.path();
    ++files;
    try {
      (void)parse_deployment(text, entry.path());
      ADD_FAILURE() << entry.path() << " was accepted";
    } catch (const DeploymentError& e) {
      EXPECT_EQ(e.line(), std::stoi(line[1])) << entry.path() << ": " << e.what();
      EXPECT_NE(e.message().find(expect[1].str()), std::string::npos) << entry.path() << ": " << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(entry.path().string() + ":" + line[1].str() + ": ", 0), 0u) << e.what();
    }
  }
  EXPECT_GE(files, 20u);
}

TEST(Deployment, AMissingFileIsNamed) {
  try {
    (void)msk::deploy::read_deployment("/no/such/deployment.textproto");
    FAIL();
  } catch (const DeploymentError& e) {
    EXPECT_EQ(e.file(), "/no/such/deployment.textproto");
    EXPECT_NE(e.message().find("cannot read"), std::string::npos);
  }
}

const char* kPipeline = R"(
name: "lab"
domain: 17
partition: "trial-3"
bus { vendor: "fastdds" }
host { name: "a" address: "10.1.0.1" }
host { name: "b" address: "10.1.0.2" }
service { name: "source" program: "msk-motion-source" host: "a" after: "fusion" finite: true
          args: ["--c3d", "${data}/walk.c3d"] }
service { name: "fusion" program: "msk-fusion" host: "b" after: "scaling" env: "OMP_NUM_THREADS=1" }
service { name: "scaling" program: "msk-scaling" host: "a" vendor: "cyclone"
          args: ["--atlas", "${deploy}/../atlas/x.textproto"] restart { policy: ON_FAILURE max_restarts: 3 backoff_s: 2 } }
service { name: "viewer" program: "msk-viewer" host: "b" port: 8081 }
)";

TEST(Deployment, ServicesComeInStartOrderWithTheirSettings) {
  const auto d = parse_deployment(kPipeline, "/etc/msk/deploy/lab.textproto", {.data_root = "/srv/data"});
  std::vector<std::string> order;
  for (const auto& s : d.services) order.push_back(s.name);
  EXPECT_EQ(order, (std::vector<std::string>{"scaling", "viewer", "fusion", "source"}));
  const auto& scaling = *d.find_service("scaling");
  EXPECT_EQ(scaling.vendor, "cyclone");
  EXPECT_EQ(scaling.args.at(1), "/etc/msk/deploy/../atlas/x.textproto");
  EXPECT_EQ(scaling.restart.kind, msk::deploy::RestartPolicy::Kind::on_failure);
  EXPECT_DOUBLE_EQ(scaling.restart.delay_s(1), 2);
  EXPECT_DOUBLE_EQ(scaling.restart.delay_s(3), 8);
  EXPECT_DOUBLE_EQ(scaling.restart.delay_s(10), 30);  // capped
  EXPECT_EQ(d.find_service("source")->args.at(1), "/srv/data/walk.c3d");
  EXPECT_EQ(d.find_service("fusion")->vendor, "fastdds");
  const auto& viewer = *d.find_service("viewer");
  EXPECT_EQ(viewer.args, (std::vector<std::string>{"--port", "8081"}));
  const auto env = msk::deploy::service_environment(d, *d.find_service("fusion"));
  for (const char* e : {"MSK_DDS_VENDOR=fastdds", "MSK_DDS_DOMAIN=17", "MSK_SERVICE_NAME=fusion", "MSK_HOST_NAME=b",
                        "MSK_DDS_PARTITION=trial-3", "OMP_NUM_THREADS=1"})
    EXPECT_NE(std::find(env.begin(), env.end(), e), env.end()) << e;
  EXPECT_EQ(d.services_on("a").size(), 2u);
}

// Shards: NAME-1..N each with --shard i/N on its host (cycled), and a service waiting for
// the sharded one waits for every shard.
TEST(Deployment, ReplicasAreShardsOnTheirHosts) {
  const auto d = parse_deployment(R"(
    name: "shards"
    host { name: "a" }
    host { name: "b" }
    service { name: "wrapping" program: "msk-wrapping" args: ["--impenetrable"]
              replicas { shards: 3 hosts: ["a", "b"] } }
    service { name: "fibres" program: "msk-fibres" host: "b" after: "wrapping" }
  )",
                                  "/x/shards.textproto");
  std::vector<std::string> order;
  for (const auto& s : d.services) order.push_back(s.name + "@" + s.host);
  EXPECT_EQ(order, (std::vector<std::string>{"wrapping-1@a", "wrapping-2@b", "wrapping-3@a", "fibres@b"}));
  EXPECT_EQ(d.find_service("wrapping-2")->args, (std::vector<std::string>{"--impenetrable", "--shard", "2/3"}));
  EXPECT_EQ(d.find_service("fibres")->after, (std::vector<std::string>{"wrapping-1", "wrapping-2", "wrapping-3"}));
  const auto env = msk::deploy::service_environment(d, *d.find_service("wrapping-3"));
  EXPECT_NE(std::find(env.begin(), env.end(), "MSK_SERVICE_NAME=wrapping-3"), env.end());
}

// Hot standbys: each shard gets one per standby host in its failover group, weaker in the
// order of the hosts, with the group's lease; every service then streams with exclusive ownership.
TEST(Deployment, StandbysJoinTheirShardsFailoverGroup) {
  const auto d = parse_deployment(R"(
    name: "standby"
    bus { cyclone_config: "cyclonedds-${host}.xml" }
    host { name: "a" }
    host { name: "b" }
    host { name: "c" }
    service { name: "fusion" program: "msk-fusion" host: "a" replicas { standby_hosts: ["b"] lease_ms: 250 } }
    service { name: "wrapping" program: "msk-wrapping" after: "fusion"
              replicas { shards: 2 hosts: ["a", "b"] standby_hosts: ["c", "b"] } }
  )",
                                  "/x/standby.textproto", {.check_files = false});
  std::vector<std::string> names;
  for (const auto& s : d.services) names.push_back(s.name + "@" + s.host);
  EXPECT_EQ(names, (std::vector<std::string>{"fusion@a", "fusion-standby@b", "wrapping-1@a", "wrapping-2@b",
                                             "wrapping-1-standby1@c", "wrapping-1-standby2@b", "wrapping-2-standby1@c",
                                             "wrapping-2-standby2@b"}));
  EXPECT_TRUE(d.exclusive_streams);
  auto env_of = [&](const std::string& name) { return msk::deploy::service_environment(d, *d.find_service(name)); };
  auto has = [](const std::vector<std::string>& env, const std::string& e) {
    return std::find(env.begin(), env.end(), e) != env.end();
  };
  for (const char* e : {"MSK_FAILOVER_GROUP=fusion", "MSK_OWNERSHIP_STRENGTH=1", "MSK_STREAM_LEASE_MS=250",
                        "MSK_STREAM_OWNERSHIP=exclusive"})
    EXPECT_TRUE(has(env_of("fusion-standby"), e)) << e;
  EXPECT_TRUE(has(env_of("fusion"), "MSK_OWNERSHIP_STRENGTH=2"));
  EXPECT_TRUE(has(env_of("wrapping-2"), "MSK_OWNERSHIP_STRENGTH=3"));
  EXPECT_TRUE(has(env_of("wrapping-2-standby2"), "MSK_OWNERSHIP_STRENGTH=1"));
  EXPECT_TRUE(has(env_of("wrapping-2-standby2"), "MSK_FAILOVER_GROUP=wrapping-2"));
  EXPECT_TRUE(has(env_of("wrapping-1"), "MSK_STREAM_LEASE_MS=300"));
  EXPECT_EQ(d.find_service("wrapping-2-standby1")->args, (std::vector<std::string>{"--shard", "2/2"}));
  EXPECT_EQ(d.find_service("wrapping-1")->after, (std::vector<std::string>{"fusion", "fusion-standby"}));
  // Each process takes its own host's config.
  EXPECT_EQ(d.find_service("fusion-standby")->config, "/x/cyclonedds-b.xml");
  EXPECT_EQ(d.find_service("wrapping-1-standby1")->config, "/x/cyclonedds-c.xml");
  EXPECT_EQ(d.find_service("wrapping-1")->config, "/x/cyclonedds-a.xml");
}

TEST(Deployment, ALosslessDeploymentSetsEveryServicesStreamMode) {
  const auto d = parse_deployment(R"(
    name: "trial"
    bus { stream_mode: "lossless" }
    service { name: "fusion" program: "msk-fusion" }
    service { name: "wrapping" program: "msk-wrapping" after: "fusion" }
  )",
                                  "/x/trial.textproto", {.check_files = false});
  EXPECT_EQ(d.stream_mode, "lossless");
  for (const auto& s : d.services) {
    const auto env = msk::deploy::service_environment(d, s);
    EXPECT_NE(std::find(env.begin(), env.end(), "MSK_STREAM_MODE=lossless"), env.end()) << s.name;
  }
  const auto live =
      parse_deployment(R"(service { name: "fusion" program: "msk-fusion" })", "/x/l.textproto", {.check_files = false});
  for (const auto& e : msk::deploy::service_environment(live, live.services[0]))
    EXPECT_EQ(e.find("MSK_STREAM_MODE"), std::string::npos) << e;
}

TEST(Deployment, SystemdUnitsFollowTheDeployment) {
  const auto d = parse_deployment(kPipeline, "/etc/msk/deploy/lab.textproto", {.data_root = "/srv/data"});
  const auto units = msk::deploy::systemd_units(d, {.host = "a", .prefix = "/opt/msk"});
  ASSERT_EQ(units.size(), 3u);
  EXPECT_EQ(units[0].name, "msk-lab-scaling.service");
  EXPECT_EQ(units[1].name, "msk-lab-source.service");
  EXPECT_EQ(units[2].name, "msk-lab.target");
  const auto& scaling = units[0].text;
  EXPECT_NE(scaling.find("Type=notify"), std::string::npos);
  EXPECT_NE(scaling.find("ExecStart=/opt/msk/bin/msk-scaling --atlas /etc/msk/deploy/../atlas/x.textproto"),
            std::string::npos);
  EXPECT_NE(scaling.find("Restart=on-failure"), std::string::npos);
  EXPECT_NE(scaling.find("RestartSec=2s"), std::string::npos);
  EXPECT_NE(scaling.find("StartLimitBurst=4"), std::string::npos);
  EXPECT_NE(scaling.find("Environment=MSK_DDS_VENDOR=cyclone"), std::string::npos);
  EXPECT_NE(scaling.find("Environment=MSK_SERVICE_NAME=scaling"), std::string::npos);
  EXPECT_NE(scaling.find("RuntimeDirectoryPreserve=restart"), std::string::npos);
  EXPECT_NE(scaling.find("Environment=MSK_STATE_DIR=%t/msk-"), std::string::npos);
  // The source waits for fusion, which runs on the other host: a comment, not an ordering.
  const auto& source = units[1].text;
  EXPECT_NE(source.find("# Waits for 'fusion' on host 'b'"), std::string::npos);
  EXPECT_EQ(source.find("After=network-online.target msk-lab-fusion"), std::string::npos);
  EXPECT_NE(units[2].text.find("Wants=msk-lab-scaling.service msk-lab-source.service"), std::string::npos);
  EXPECT_THROW(msk::deploy::systemd_units(d, {.host = "c", .prefix = "/opt/msk"}), DeploymentError);
}

TEST(Deployment, SystemdQuotingKeepsArgumentsWhole) {
  EXPECT_EQ(msk::deploy::systemd_quote("plain"), "plain");
  EXPECT_EQ(msk::deploy::systemd_quote("two words"), "\"two words\"");
  EXPECT_EQ(msk::deploy::systemd_quote("50%"), "50%%");
  EXPECT_EQ(msk::deploy::systemd_quote("$HOME"), "$$HOME");
  EXPECT_EQ(msk::deploy::systemd_quote("a\"b"), "\"a\\\"b\"");
  EXPECT_EQ(msk::deploy::systemd_quote(""), "\"\"");
}

}  // namespace
