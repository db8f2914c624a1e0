// The bridge's bus side: model, marker set and per-frame topics into the scene.
#include <viewer_node/viewer_bridge.hpp>

#include <bus/sample_info.hpp>
#include <model/wire_conversion.hpp>
#include <wire/cdr.hpp>

namespace msk::viewer {

namespace {

bus::QosSettings stream_qos(int32_t depth) { return bus::qos_for(bus::QosProfile::stream, depth); }

/// The instance a per-frame sample belongs to: its subject, and its muscle where it has one.
template <class T>
std::string instance_of(const T& s) {
  if constexpr (requires { s.muscle; })
    return s.subject + "/" + s.muscle;
  else
    return s.subject;
}

/// The topic each per-frame type arrives on.
template <class T>
const char* topic_of() {
  using namespace msk::wire;
  if constexpr (std::is_same_v<T, MarkerFrame>) return topics::markers;
  if constexpr (std::is_same_v<T, RegionPoses>) return topics::regions;
  if constexpr (std::is_same_v<T, JointCentres>) return topics::joints;
  if constexpr (std::is_same_v<T, LineOfActionPaths>) return topics::lines;
  if constexpr (std::is_same_v<T, DeformedMesh>) return topics::meshes;
  if constexpr (std::is_same_v<T, FibreSet>) return topics::fibres;
}

}  // namespace

ViewerBridge::ViewerBridge(const bus::Participant& participant, Scene& scene, ProblemLog& problems,
                           ViewerBridgeOptions options)
    : scene_(scene),
      problems_(problems),
      options_(std::move(options)),
      assembler_(participant, options_.model_subject),
      marker_set_(participant, topics::marker_set, bus::QosProfile::model),
      markers_(participant, topics::markers, stream_qos(options_.stream_depth)),
      regions_(participant, topics::regions, stream_qos(options_.stream_depth)),
      joints_(participant, topics::joints, stream_qos(options_.stream_depth)),
      lines_(participant, topics::lines, stream_qos(options_.stream_depth)),
      meshes_(participant, topics::meshes, stream_qos(options_.stream_depth)),
      fibres_(participant, topics::fibres, stream_qos(options_.stream_depth)),
      status_(participant, "viewer"),
      matches_(participant, status_.service()) {
  matches_.watch(markers_);
  matches_.watch(regions_);
  matches_.watch(joints_);
  matches_.watch(lines_);
  matches_.watch(meshes_);
  matches_.watch(fibres_);
  waitset_.attach(marker_set_);
  waitset_.attach(markers_);
  waitset_.attach(regions_);
  waitset_.attach(joints_);
  waitset_.attach(lines_);
  waitset_.attach(meshes_);
  waitset_.attach(fibres_);
}

template <class T>
void ViewerBridge::to_foxglove(const char* topic, const T& sample, const std::string& key, bool always) {
  if (!foxglove_ || !(always || foxglove_->has_clients())) return;
  // Encoded again from the typed sample (the bridge's readers are typed): the same values, the
  // same plain CDR a recorder stores.
  if (auto error = foxglove_->add(topic, bus::type_support<T>().type_name, cdr::encode(sample), bus::now_ns(), key))
    problems_.report("foxglove scene", *error);
}

void ViewerBridge::model_to_foxglove(const model::PatientModel& m) {
  if (!foxglove_) return;
  foxglove_->begin_model();
  // Parts before the info that lists them, so the scene knows the muscles' meshes first.
  for (const auto& r : m.regions) to_foxglove(model::topics::regions, model::to_wire(r, m), r.name, true);
  for (const auto& j : m.joints) to_foxglove(model::topics::joints, model::to_wire(j, m), j.name, true);
  for (const auto& mu : m.muscles) to_foxglove(model::topics::muscles, model::to_wire(mu, m), mu.name, true);
  for (const auto& p : m.meshes) to_foxglove(model::topics::meshes, model::to_wire(p, m), p.name, true);
  to_foxglove(model::topics::info, model::to_wire_info(m), m.subject, true);
}

void ViewerBridge::take_model() {
  if (auto m = assembler_.poll()) {
    scene_.set_model(*m);
    model_to_foxglove(*m);
  }
  const auto& rejected = assembler_.rejected();
  for (; rejected_seen_ < rejected.size(); ++rejected_seen_) {
    ++counters_.rejected_parts;
    problems_.report("model part rejected",
                     "model part rejected, the previous model stays: " + rejected[rejected_seen_]);
  }
  while (auto s = marker_set_.try_take()) {
    if (scene_.revision() != 0 && !options_.model_subject.empty() && s->data.subject != options_.model_subject)
      continue;
    to_foxglove(topics::marker_set, s->data, s->data.subject, true);
    scene_.set_marker_names(std::move(s->data.names));
  }
}

template <class T>
int ViewerBridge::drain(bus::Reader<T>& reader) {
  int n = 0;
  while (auto r = reader.try_take()) {
    ++n;
    ++counters_.samples_in;
    latency_sum_s_ += static_cast<double>(bus::now_ns() - r->data.header.source_stamp_ns) * 1e-9;
    to_foxglove(topic_of<T>(), r->data, instance_of(r->data));
    try {
      scene_.apply(r->data);
      // At once, not after the batch: the server composes while the next samples are taken.
      if (on_change_) on_change_();
    } catch (const InputError& e) {
      ++counters_.refused;
      scene_.count_refused(e.problem());
      // Frames that come before the model are expected while a pipeline starts: counted only.
      if (e.problem() != InputProblem::no_model) problems_.report(to_string(e.problem()), e.what());
    }
  }
  return n;
}

int ViewerBridge::spin_once(std::chrono::milliseconds timeout) {
  waitset_.wait(timeout);
  take_model();
  const int n = drain(regions_) + drain(joints_) + drain(markers_) + drain(lines_) + drain(meshes_) + drain(fibres_);
  if (counters_.samples_in > 0)
    counters_.mean_bus_latency_s = latency_sum_s_ / static_cast<double>(counters_.samples_in);
  report_status();
  return n;
}

bool ViewerBridge::wait_for_model(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (scene_.revision() == 0) {
    if (std::chrono::steady_clock::now() >= end) return false;
    spin_once(std::chrono::milliseconds(20));
  }
  return true;
}

void ViewerBridge::report_status() { status_.update(report()); }

runtime::StatusReport ViewerBridge::report() const {
  const auto last = problems_.last();
  std::string message = scene_.revision() == 0 ? "serving, waiting for a model"
                                               : "serving model revision " + std::to_string(scene_.revision());
  if (!last.empty()) message += "; last bad input: " + last;
  // Bad input is ignored, not a fault of the bridge: it keeps serving.
  return {.state = runtime::State::ready,
          .model_revision = scene_.revision(),
          .frames_in = counters_.samples_in,
          .frames_out = counters_.samples_in - counters_.refused,
          .bad_samples = counters_.refused + counters_.rejected_parts,
          .mean_latency_s = counters_.mean_bus_latency_s,
          .message = std::move(message)};
}

}  // namespace msk::viewer
