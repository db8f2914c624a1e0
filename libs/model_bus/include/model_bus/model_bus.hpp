#pragma once
/// \file The patient model on the bus: one keyed, transient-local instance per part, all
/// with one revision number, and an assembler that hands out a model only once every part
/// of one revision has arrived.
#include <model/patient_model.hpp>

#include <bus/participant.hpp>
#include <bus/reader.hpp>
#include <bus/waitset.hpp>
#include <bus/writer.hpp>
#include <wire/types.hpp>

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace msk::model {

/// Topic names of the model's parts.
namespace topics {
inline constexpr const char* info = "model/info";
inline constexpr const char* meshes = "model/meshes";
inline constexpr const char* regions = "model/regions";
inline constexpr const char* joints = "model/joints";
inline constexpr const char* muscles = "model/muscles";
}  // namespace topics

/// Publishes whole models. Valid once constructed.
class ModelPublisher {
 public:
  explicit ModelPublisher(const bus::Participant& participant);
  /// Publishes every part of `model`, then its ModelInfo (so an assembler that has the info
  /// knows the whole part list). \throws bus::BusError.
  void publish(const PatientModel& model);
  /// Waits until `n` assemblers (readers of model/info) are matched.
  bool wait_for_subscribers(size_t n, std::chrono::milliseconds timeout) const;

 private:
  bus::Writer<msk::wire::ModelInfo> info_;
  bus::Writer<msk::wire::MeshPart> meshes_;
  bus::Writer<msk::wire::BodyRegion> regions_;
  bus::Writer<msk::wire::JointDefinition> joints_;
  bus::Writer<msk::wire::MuscleDefinition> muscles_;
};

/// Collects model parts from the bus and reassembles complete models.
class ModelAssembler {
 public:
  /// Listens for the model of `subject` (empty: the first subject announced).
  explicit ModelAssembler(const bus::Participant& participant, std::string subject = {});

  /// Takes what has arrived; returns the newest complete model not returned before.
  std::optional<PatientModel> poll();
  /// Waits until a complete model arrives or `timeout` passes, taking parts as they arrive.
  std::optional<PatientModel> wait(std::chrono::milliseconds timeout);
  /// The parts still missing for the newest announced revision, e.g. "mesh femur_r
  /// (revision 2)"; empty when complete or when no ModelInfo has arrived (then "model/info").
  std::vector<std::string> missing() const;
  /// Parts that were rejected as malformed, with the reason (newest last).
  const std::vector<std::string>& rejected() const noexcept { return rejected_; }

 private:
  template <class Wire, class Part>
  void drain(bus::Reader<Wire>& reader, std::map<std::string, Part>& parts, std::map<std::string, uint32_t>& revisions);
  bool complete() const;

  std::string subject_;
  bus::Reader<msk::wire::ModelInfo> info_reader_;
  bus::Reader<msk::wire::MeshPart> mesh_reader_;
  bus::Reader<msk::wire::BodyRegion> region_reader_;
  bus::Reader<msk::wire::JointDefinition> joint_reader_;
  bus::Reader<msk::wire::MuscleDefinition> muscle_reader_;
  std::unique_ptr<bus::WaitSet> arrivals_;  // the five readers; after them, so it goes first
  std::optional<msk::wire::ModelInfo> info_;
  std::map<std::string, MeshPart> meshes_;
  std::map<std::string, Region> regions_;
  std::map<std::string, Joint> joints_;
  std::map<std::string, Muscle> muscles_;
  std::map<std::string, uint32_t> mesh_rev_, region_rev_, joint_rev_, muscle_rev_;
  uint32_t delivered_revision_ = 0;
  std::vector<std::string> rejected_;
};

}  // namespace msk::model
