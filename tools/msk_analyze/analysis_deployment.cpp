#include "analysis_deployment.hpp"

#include <google/protobuf/text_format.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace msk::analysis::cli {
namespace {

bool live_only(const deploy::proto::Service& s) {
  return s.program() == "msk-viewer" || s.program() == "msk-motion-source" || s.program() == "msk-bag";
}

deploy::proto::Service* add_service(deploy::proto::Deployment& d, const std::string& name, const std::string& program,
                                    std::vector<std::string> args) {
  auto* s = d.add_service();
  s->set_name(name);
  s->set_program(program);
  for (auto& a : args) s->add_args(std::move(a));
  return s;
}

}  // namespace

bool lines_only(const ModelPipeline& pipeline) { return pipeline.model.ends_with(".osim"); }

const std::vector<std::string>& recorded_topics() {
  // The whole model, so a recording alone can be analysed again.
  static const std::vector<std::string> topics{"model/info",    "model/regions",     "model/joints",   "model/meshes",
                                               "model/muscles", "motion/marker_set", "motion/regions", "motion/joints",
                                               "muscle/lines",  "muscle/mesh",       "muscle/fibres"};
  return topics;
}

deploy::proto::Deployment model_pipeline(const ModelPipeline& p) {
  deploy::proto::Deployment d;
  d.set_name("analysis");
  d.add_host()->set_name("localhost");
  deploy::proto::Service* model = nullptr;
  const bool lines_only = cli::lines_only(p);
  if (p.model == "phantom") {
    model = add_service(d, "model", "msk-scaling", {"--phantom", "--phantom-patient", "--publish", "--quiet"});
  } else {
    std::vector<std::string> args{"publish", std::filesystem::absolute(p.model).string()};
    if (lines_only) args.insert(args.begin() + 1, "--osim");
    if (p.model.ends_with(".textproto"))
      args.insert(args.end(), {"--data-root", p.data_root.empty() ? "${data}" : p.data_root});
    model = add_service(d, "model", "msk-model", args);
  }
  model->set_ready_timeout_s(600);
  std::vector<std::string> fusion{"--quiet"};
  fusion.insert(fusion.end(), p.fusion_args.begin(), p.fusion_args.end());
  std::vector<std::tuple<std::string, std::string, std::vector<std::string>>> stages{
      {"fusion", "msk-fusion", fusion}, {"wrapping", "msk-wrapping", {"--quiet"}}};
  if (lines_only)
    std::get<2>(stages.back()).push_back("--no-deform");
  else
    stages.push_back({"fibres", "msk-fibres", {"--quiet"}});
  for (const auto& [name, program, args] : stages) {
    auto* s = add_service(d, name, program, args);
    s->add_after("model");
    s->set_ready_timeout_s(600);
  }
  return d;
}

deploy::proto::Deployment analysis_deployment(deploy::proto::Deployment d, const TrialSource& trial,
                                              const std::filesystem::path& recording, int domain,
                                              const std::string& host) {
  const auto ext = trial.file.extension().string();
  if (!trial.phantom_walk && ext != ".c3d" && ext != ".trc" && ext != ".mcap")
    throw std::invalid_argument("trial " + trial.file.string() + ": a .c3d, .trc or .mcap file");
  if (ext == ".mcap" && trial.frames > 0)
    throw std::invalid_argument("trial " + trial.file.string() + ": a recording is played whole (no frame count)");
  const std::string file = std::filesystem::absolute(trial.file).string();
  std::string program = "msk-motion-source";
  std::vector<std::string> input{"--phantom"};
  if (ext == ".mcap") {
    program = "msk-bag";
    input = {
        "play", file,        "--topic", "motion/marker_set", "--topic", "motion/markers", "--fast", "--wait-readers",
        "120",  "--readers", "1",       "--settle",          "3"};
  } else if (!trial.phantom_walk) {
    input = {ext == ".c3d" ? "--c3d" : "--trc", file};
  }
  std::vector<std::string> removed;
  auto* services = d.mutable_service();
  for (int i = services->size(); i-- > 0;)
    if (live_only(services->Get(i))) removed.push_back(services->Get(i).name()), services->DeleteSubrange(i, 1);
  std::vector<std::string> kept;
  for (auto& s : *services) {
    auto* after = s.mutable_after();
    for (int k = after->size(); k-- > 0;)
      if (std::find(removed.begin(), removed.end(), after->Get(k)) != removed.end()) after->DeleteSubrange(k, 1);
    kept.push_back(s.name());
  }
  d.mutable_bus()->set_stream_mode("lossless");
  // The deformed surfaces come with their derivatives, so fibres embedded in them get their
  // moment arms (kinematic fibres differentiate their blend themselves).
  const auto has = [](const deploy::proto::Service& s, const std::string& arg) {
    return std::find(s.args().begin(), s.args().end(), arg) != s.args().end();
  };
  const bool embedded = std::any_of(services->begin(), services->end(),
                                    [&](const auto& s) { return s.program() == "msk-fibres" && !has(s, "kinematic"); });
  for (auto& s : *services)
    if (embedded && s.program() == "msk-wrapping" && !has(s, "--no-deform") && !has(s, "--surface-derivatives"))
      s.add_args("--surface-derivatives");
  if (domain >= 0) d.set_domain(static_cast<uint32_t>(domain));
  std::string on = host;
  if (on.empty() && d.host_size() > 0) on = d.host(0).name();
  if (!on.empty() && std::none_of(d.host().begin(), d.host().end(), [&](const auto& h) { return h.name() == on; }))
    throw std::invalid_argument("host '" + on + "' is not in the deployment");
  std::vector<std::string> record{"record", "-o",       std::filesystem::absolute(recording).string(),
                                  "--name", "analysis", "--quiet"};
  for (const auto& t : recorded_topics()) record.insert(record.end(), {"--topic", t});
  // Ready (and the source started) only once the stages' volatile streams have a writer matched.
  std::vector<std::string> streams{"motion/regions", "motion/joints", "muscle/lines", "muscle/mesh"};
  if (std::any_of(services->begin(), services->end(), [](const auto& s) { return s.program() == "msk-fibres"; }))
    streams.push_back("muscle/fibres");
  for (const auto& t : streams) record.insert(record.end(), {"--ready-when-matched", t});
  auto* recorder = add_service(d, "analysis-recorder", "msk-bag", record);
  recorder->set_finite(true);
  recorder->set_ready_timeout_s(600);  // the stages come up after the model, which may take minutes
  // Every reader has matched its writer before the first frame: the source waits for fusion's
  // reader of the markers, then 3 s for the stages downstream (a volatile reader misses what
  // was written before it matched).
  if (trial.frames > 0) input.insert(input.end(), {"--end-frame", std::to_string(trial.frames)});
  if (program == "msk-motion-source")
    input.insert(input.end(),
                 {"--fast", "--wait-subscribers", "1", "--wait-timeout", "120", "--settle", "3", "--quiet"});
  auto* source = add_service(d, "analysis-source", program, input);
  source->set_finite(true);
  source->add_after("analysis-recorder");
  for (const auto& k : kept) source->add_after(k);
  if (!on.empty()) recorder->set_host(on), source->set_host(on);
  return d;
}

namespace {

std::string anchor_config(const std::string& config, const std::filesystem::path& deploy_dir) {
  if (config.empty() || std::filesystem::path(config).is_absolute()) return config;
  return (deploy_dir / config).string();
}

}  // namespace

bool deforms_surfaces(const deploy::proto::Deployment& d) {
  return std::any_of(d.service().begin(), d.service().end(), [](const auto& s) {
    return s.program() == "msk-wrapping" &&
           std::find(s.args().begin(), s.args().end(), "--no-deform") == s.args().end();
  });
}

deploy::proto::Deployment anchored(deploy::proto::Deployment d, const std::filesystem::path& deploy_dir) {
  const std::string dir = std::filesystem::absolute(deploy_dir).string();
  auto* bus = d.mutable_bus();
  bus->set_cyclone_config(anchor_config(bus->cyclone_config(), dir));
  bus->set_fastdds_config(anchor_config(bus->fastdds_config(), dir));
  for (auto& s : *d.mutable_service()) {
    s.set_config(anchor_config(s.config(), dir));
    for (auto& a : *s.mutable_args())
      for (auto at = a.find("${deploy}"); at != std::string::npos; at = a.find("${deploy}", at + dir.size()))
        a.replace(at, 9, dir);
  }
  return d;
}

deploy::proto::Deployment read_deployment_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  deploy::proto::Deployment d;
  // The launcher's own check (msk-launch check) names the line of any fault; this only reads.
  if (!google::protobuf::TextFormat::ParseFromString(text.str(), &d))
    throw std::runtime_error(file.string() + ": not a deployment file (msk-launch check " + file.string() +
                             " names the fault)");
  return d;
}

void write_deployment_text(const std::filesystem::path& file, const deploy::proto::Deployment& d) {
  std::string text;
  google::protobuf::TextFormat::Printer printer;
  if (!printer.PrintToString(d, &text)) throw std::runtime_error(file.string() + ": cannot be formatted");
  std::ofstream out(file, std::ios::binary);
  out << "# Made by msk-analyze: the pipeline, lossless, with the trial as source and a recorder.\n" << text;
  if (!out.flush()) throw std::runtime_error(file.string() + ": cannot be written");
}

}  // namespace msk::analysis::cli
