#include <deploy/deployment.hpp>
#include <deploy/programs.hpp>

#include <algorithm>
#include <stdexcept>

namespace msk::deploy {

const std::vector<Program>& programs() {
  static const std::vector<Program> all{
      {"msk-scaling", "scaling", false, "scales an atlas to a patient and publishes the model (--publish)"},
      {"msk-model", "model", false, "publishes a model bundle, manifest or the phantom (publish)"},
      {"msk-motion-source", "source", false, "streams a marker trial as live motion"},
      {"msk-fusion", "fusion", false, "markers in, region poses and joint centres out", false, true},
      {"msk-wrapping", "wrapping", false, "region poses in, lines of action and deformed muscles out", true, true},
      {"msk-fibres", "fibres", false, "deformed muscles or region poses in, fibres out", true, true},
      {"msk-viewer", "viewer", true, "the pipeline in a browser"},
      {"msk-bag", "recorder", false, "records topics to MCAP (record) or plays them back (play)"},
  };
  return all;
}

namespace {

const std::string kModel = "model/*";  // every part of the model: info, meshes, regions, joints, muscles

// What each program's nodes create, besides the status every service writes.
TopicAccess program_access(const std::string& program) {
  if (program == "msk-scaling") return {{kModel}, {"scaling/landmarks", "scaling/request"}};
  if (program == "msk-model") return {{kModel}, {}};
  if (program == "msk-motion-source") return {{"motion/marker_set", "motion/markers"}, {}};
  if (program == "msk-fusion")
    return {{"motion/regions", "motion/joints"},
            {kModel, "motion/marker_set", "motion/markers", "fusion/retargeting", "status/matches"}};
  if (program == "msk-wrapping") return {{"muscle/lines", "muscle/mesh"}, {kModel, "motion/regions"}};
  if (program == "msk-fibres") return {{"muscle/fibres"}, {kModel, "motion/regions", "muscle/mesh"}};
  if (program == "msk-viewer") return {{}, {kModel, "motion/*", "muscle/*", "status/*"}};
  throw std::invalid_argument("no topic table for program '" + program + "'");
}

void add_unique(std::vector<std::string>& to, const std::vector<std::string>& topics) {
  for (const auto& t : topics)
    if (std::find(to.begin(), to.end(), t) == to.end()) to.push_back(t);
}

bool replicated(const ServiceSpec& s) {
  return std::any_of(s.env.begin(), s.env.end(), [](const std::string& e) { return e.starts_with("MSK_FAILOVER_GROUP="); });
}

bool plays(const ServiceSpec& s) { return s.program == "msk-bag" && !s.args.empty() && s.args.front() == "play"; }

// The recorder and player of a deployment: what its other services write (record) or read (play).
TopicAccess bag_access(const Deployment& d, const ServiceSpec& bag) {
  const bool play = plays(bag);
  TopicAccess union_of;
  for (const auto& s : d.services) {
    if (s.program == "msk-bag") continue;
    const auto a = topic_access(d, s);
    add_unique(union_of.publish, a.publish);
    add_unique(union_of.subscribe, a.subscribe);
  }
  if (play) {
    std::erase_if(union_of.subscribe, [](const std::string& t) { return t.starts_with("status/"); });
    return {union_of.subscribe, {}};
  }
  return {{}, union_of.publish};
}

}  // namespace

TopicAccess topic_access(const Deployment& deployment, const ServiceSpec& service) {
  TopicAccess a = service.program == "msk-bag" ? bag_access(deployment, service) : program_access(service.program);
  add_unique(a.publish, {"status/services"});
  // A service with stream readers tells what they have matched (a writer that holds its first
  // frame until its readers have matched it reads that): all but the model's and the
  // source's writers, and the player's.
  if (service.program != "msk-scaling" && service.program != "msk-model" && service.program != "msk-motion-source" &&
      !plays(service))
    add_unique(a.publish, {"status/matches"});
  if (service.program == "msk-bag") add_unique(a.subscribe, {"recorder/control"});
  if (replicated(service)) {
    add_unique(a.publish, {"status/failover"});
    add_unique(a.subscribe, {"status/failover"});
  }
  return a;
}

TopicAccess launcher_access() { return {{"status/launch"}, {"status/services", "status/launch", "status/failover"}}; }

TopicAccess monitor_access() { return {{}, {"status/*"}}; }

TopicAccess operator_access() { return {{"recorder/control"}, {"status/*"}}; }

const Program* find_program(const std::string& name) {
  for (const auto& p : programs())
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace msk::deploy
