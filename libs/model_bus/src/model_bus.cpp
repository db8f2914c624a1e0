#include <model_bus/model_bus.hpp>
#include <model/wire_conversion.hpp>

#include <thread>

namespace msk::model {
namespace {

constexpr int32_t kModelDepth = 1;  // transient-local, keep-last 1 per part

template <class Writer, class Parts>
void publish_all(Writer& writer, const Parts& parts, const PatientModel& model) {
  for (const auto& p : parts) writer.write(to_wire(p, model));
}

}  // namespace

ModelPublisher::ModelPublisher(const bus::Participant& p)
    : info_(p, topics::info, bus::QosProfile::model, kModelDepth),
      meshes_(p, topics::meshes, bus::QosProfile::model, kModelDepth),
      regions_(p, topics::regions, bus::QosProfile::model, kModelDepth),
      joints_(p, topics::joints, bus::QosProfile::model, kModelDepth),
      muscles_(p, topics::muscles, bus::QosProfile::model, kModelDepth) {}

void ModelPublisher::publish(const PatientModel& model) {
  publish_all(meshes_, model.meshes, model);
  publish_all(regions_, model.regions, model);
  publish_all(joints_, model.joints, model);
  publish_all(muscles_, model.muscles, model);
  info_.write(to_wire_info(model));
}

bool ModelPublisher::wait_for_subscribers(size_t n, std::chrono::milliseconds timeout) const {
  return info_.wait_for_matched(n, timeout);
}

ModelAssembler::ModelAssembler(const bus::Participant& p, std::string subject)
    : subject_(std::move(subject)),
      info_reader_(p, topics::info, bus::QosProfile::model),
      mesh_reader_(p, topics::meshes, bus::QosProfile::model),
      region_reader_(p, topics::regions, bus::QosProfile::model),
      joint_reader_(p, topics::joints, bus::QosProfile::model),
      muscle_reader_(p, topics::muscles, bus::QosProfile::model),
      arrivals_(std::make_unique<bus::WaitSet>()) {
  arrivals_->attach(info_reader_);
  arrivals_->attach(mesh_reader_);
  arrivals_->attach(region_reader_);
  arrivals_->attach(joint_reader_);
  arrivals_->attach(muscle_reader_);
}

template <class Wire, class Part>
void ModelAssembler::drain(bus::Reader<Wire>& reader, std::map<std::string, Part>& parts,
                           std::map<std::string, uint32_t>& revisions) {
  while (auto r = reader.try_take()) {
    if (!subject_.empty() && r->data.subject != subject_) continue;
    try {
      Part part = from_wire(r->data);
      revisions[part.name] = r->data.revision;
      parts[part.name] = std::move(part);
    } catch (const ModelError& e) {
      rejected_.push_back(std::string(reader.topic()) + ": " + e.what());
    }
  }
}

std::optional<PatientModel> ModelAssembler::poll() {
  while (auto r = info_reader_.try_take()) {
    if (subject_.empty()) subject_ = r->data.subject;
    if (r->data.subject != subject_) continue;
    if (!info_ || r->data.revision >= info_->revision) info_ = std::move(r->data);
  }
  drain(mesh_reader_, meshes_, mesh_rev_);
  drain(region_reader_, regions_, region_rev_);
  drain(joint_reader_, joints_, joint_rev_);
  drain(muscle_reader_, muscles_, muscle_rev_);
  if (!info_ || info_->revision == delivered_revision_ || !complete()) return std::nullopt;
  PatientModel model{.subject = info_->subject, .revision = info_->revision, .source = info_->source};
  for (const auto& n : info_->regions) model.regions.push_back(regions_.at(n));
  for (const auto& n : info_->meshes) model.meshes.push_back(meshes_.at(n));
  for (const auto& n : info_->muscles) model.muscles.push_back(muscles_.at(n));
  // Joints are not listed in ModelInfo: take those of this revision.
  for (const auto& [name, joint] : joints_)
    if (joint_rev_.at(name) == info_->revision) model.joints.push_back(joint);
  delivered_revision_ = info_->revision;
  return model;
}

std::optional<PatientModel> ModelAssembler::wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    // The waitset counts arrivals since its last wait, so parts that come during poll() wake it.
    if (auto m = poll()) return m;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    arrivals_->wait(left);
  }
}

std::vector<std::string> ModelAssembler::missing() const {
  if (!info_) return {std::string(topics::info)};
  std::vector<std::string> out;
  const std::string rev = " (revision " + std::to_string(info_->revision) + ")";
  auto check = [&](const char* what, const std::vector<std::string>& names, const std::map<std::string, uint32_t>& revs) {
    for (const auto& n : names) {
      auto it = revs.find(n);
      if (it == revs.end() || it->second != info_->revision)
        out.push_back(std::string(what).append(" ").append(n).append(rev));
    }
  };
  check("region", info_->regions, region_rev_);
  check("mesh", info_->meshes, mesh_rev_);
  check("muscle", info_->muscles, muscle_rev_);
  return out;
}

bool ModelAssembler::complete() const { return missing().empty(); }

}  // namespace msk::model
