#include <scaling_node/scaling_node.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace msk::scaling {

PatientLandmarks from_wire(const wire::LandmarkSet& set) {
  PatientLandmarks out{.source =
                           std::string(topics::landmarks) + " sample '" + set.set_name + "' of '" + set.subject + "'"};
  for (const auto& l : set.landmarks) {
    const Eigen::Vector3d p(l.position.x, l.position.y, l.position.z);
    if (!p.allFinite()) throw std::invalid_argument(out.source + ": landmark '" + l.name + "' is not finite");
    out.landmarks.push_back({.name = l.name, .position = p});
  }
  return out;
}

ScalingNode::ScalingNode(const bus::Participant& participant, model::PatientModel atlas, ScalingOptions options)
    : atlas_(std::move(atlas)),
      options_(std::move(options)),
      publisher_(participant),
      landmarks_(participant, topics::landmarks, bus::QosProfile::model),
      requests_(participant, topics::request, bus::QosProfile::stream),
      status_(participant, "scaling"),
      revision_(atlas_.revision) {}

const ScalingResult& ScalingNode::rescale(const PatientLandmarks& patient, Method method,
                                          std::optional<bool> multi_resolution) {
  ScalingOptions o = options_;
  o.method = method;
  if (multi_resolution) o.laplacian.multi_resolution = *multi_resolution;
  ScalingResult r = scale_model(atlas_, patient, o);
  r.model.revision = ++revision_;
  publisher_.publish(r.model);
  patient_ = patient;
  last_ = std::move(r);
  status_.update(report());
  return *last_;
}

int ScalingNode::poll() {
  int done = 0;
  auto attempt = [&](const std::string& what, auto&& run) {
    try {
      run();
      ++done;
    } catch (const std::exception& e) {
      ++bad_samples_;
      last_error_ = what + ": " + e.what();
      status_.update(report(runtime::State::degraded, last_error_));
    }
  };
  while (auto s = landmarks_.try_take()) {
    if (s->data.subject != atlas_.subject || s->data.set_name != "patient") continue;
    attempt(std::string(topics::landmarks), [&] { rescale(from_wire(s->data), options_.method); });
  }
  while (auto s = requests_.try_take()) {
    if (s->data.subject != atlas_.subject) continue;
    attempt(std::string(topics::request) + " " + std::to_string(s->data.request_id), [&] {
      if (!patient_) throw std::invalid_argument("no patient landmarks yet");
      const Method m = s->data.method.empty() ? options_.method : parse_method(s->data.method);
      const PatientLandmarks patient = *patient_;
      rescale(patient, m, s->data.multi_resolution);
    });
  }
  status_.update(report());
  return done;
}

bool ScalingNode::wait_for_subscribers(size_t n, std::chrono::milliseconds timeout) const {
  return publisher_.wait_for_subscribers(n, timeout);
}

runtime::StatusReport ScalingNode::report() const {
  if (!last_) return report(runtime::State::starting, "scaling '" + atlas_.subject + "'");
  char rms[32];
  std::snprintf(rms, sizeof rms, "%.2f", last_->report.landmark_rms_m * 1e3);
  return report(runtime::State::ready, "published '" + last_->model.subject + "' revision " +
                                           std::to_string(revision_) + ", landmark rms " + rms + " mm");
}

runtime::StatusReport ScalingNode::report(runtime::State state, std::string message) const {
  return {.state = state, .model_revision = revision_, .bad_samples = bad_samples_, .message = std::move(message)};
}

}  // namespace msk::scaling
