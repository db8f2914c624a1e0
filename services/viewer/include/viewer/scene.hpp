#pragma once
/// \file What the browsers are shown: the patient model and the newest value of every per-frame
/// item (region poses, joint coordinates, markers, and per muscle its lines of action, deformed
/// surface and fibres), each with an update count, so each browser can be sent exactly what
/// changed since its previous message, at its newest value (PROTOCOL.md). Thread-safe: the bus
/// thread applies samples while the server thread composes messages.
#include <viewer/message.hpp>

#include <model/patient_model.hpp>
#include <wire/types.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace msk::viewer {

/// Why a sample was refused.
enum class InputProblem {
  no_model,        ///< a frame before any model
  stale_revision,  ///< a frame computed against another model revision
  unknown_muscle,  ///< a frame for a muscle the model does not have
  bad_sample,      ///< arrays that do not fit the model, or non-finite values
};

/// The lower-case name of `problem` ("no model", "stale revision", ...).
const char* to_string(InputProblem problem) noexcept;

/// Thrown by Scene::apply for a sample it refuses; the scene is unchanged.
class InputError : public std::runtime_error {
 public:
  InputError(InputProblem problem, const std::string& what) : std::runtime_error(what), problem_(problem) {}
  InputProblem problem() const noexcept { return problem_; }

 private:
  InputProblem problem_;
};

/// What one browser has been sent; owned by its session, passed to Scene::next_message.
struct ClientCursor {
  uint64_t model_generation = 0;         ///< the scene's model generation sent (0: none yet)
  std::map<std::string, uint64_t> sent;  ///< item key -> the item's update count when sent
  bool paused = false;                   ///< frames are held back (the model still goes)
};

/// A message for one browser.
struct OutgoingMessage {
  std::shared_ptr<const std::string> bytes;
  bool model = false;  ///< the model message (else a frame message)
};

/// Counters of the samples applied and refused.
struct SceneCounters {
  uint64_t models = 0;   ///< model revisions taken
  uint64_t applied = 0;  ///< per-frame samples applied
  std::map<InputProblem, uint64_t> refused;
};

class Scene {
 public:
  Scene() = default;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  /// Takes a new model (every per-frame item is dropped) and encodes its message once.
  void set_model(const model::PatientModel& model);
  /// Sets the trial's marker names (motion/marker_set); the model message is sent again.
  void set_marker_names(std::vector<std::string> names);

  /// Apply one sample: it becomes the item's newest value.
  /// \throws InputError (the scene unchanged) naming the topic, subject, muscle and frame
  ///   when there is no model, the sample is for another revision or an unknown muscle, or
  ///   its arrays do not fit the model (vertex count, fibre point count) or hold NaN/inf.
  void apply(const msk::wire::RegionPoses& poses);
  /// \copydoc apply(const msk::wire::RegionPoses&)
  void apply(const msk::wire::JointCentres& joints);
  /// \copydoc apply(const msk::wire::RegionPoses&)
  void apply(const msk::wire::MarkerFrame& markers);
  /// \copydoc apply(const msk::wire::RegionPoses&)
  void apply(const msk::wire::LineOfActionPaths& lines);
  /// \copydoc apply(const msk::wire::RegionPoses&)
  void apply(const msk::wire::DeformedMesh& mesh);
  /// \copydoc apply(const msk::wire::RegionPoses&)
  void apply(const msk::wire::FibreSet& fibres);

  /// Counts a refused sample (Scene::apply throws without counting, so a caller that
  /// refuses a sample itself counts it the same way).
  void count_refused(InputProblem problem);

  /// The next message for the browser at `cursor`, which it advances: the model message when
  /// the browser has not had the current one, else a frame message of every item changed
  /// since its previous one (nullopt when nothing changed, there is no model, or paused).
  std::optional<OutgoingMessage> next_message(ClientCursor& cursor) const;

  /// Bumped by every change; a server waits for it to move.
  uint64_t version() const;
  /// The frame index of the newest value of item `key` ("poses", "joints", "markers",
  /// "lines/<muscle>", "meshes/<muscle>", "fibres/<muscle>"); nullopt when it has none.
  std::optional<uint64_t> frame_of(const std::string& key) const;
  /// The model revision followed (0 before a model).
  uint32_t revision() const;
  SceneCounters counters() const;

  /// One per-frame item; defined inside the library.
  struct Item;

 private:
  void store(const std::string& key, Item item);
  /// The frame message of `changed` (keys and items), outside the lock.
  static std::shared_ptr<const std::string> compose_frame(
      const std::vector<std::pair<std::string, std::shared_ptr<const Item>>>& changed, uint32_t revision,
      uint64_t skipped);
  void encode_model();
  /// Throws unless the sample's subject and revision are the model's (call under the lock).
  void check_header(const char* topic, const std::string& subject, const std::string& what,
                    const msk::wire::FrameHeader& header) const;
  /// Throws unless the model has `muscle` (call under the lock).
  void check_muscle(const char* topic, const std::string& muscle, const msk::wire::FrameHeader& header) const;
  const model::MeshPart& muscle_mesh(const char* topic, const std::string& muscle, const std::string& what) const;

  mutable std::mutex mutex_;
  std::shared_ptr<const model::PatientModel> model_;
  std::vector<std::string> marker_names_;
  uint64_t model_generation_ = 0;
  std::shared_ptr<const std::string> model_message_;
  std::map<std::string, std::shared_ptr<const Item>> items_;
  uint64_t version_ = 0;
  SceneCounters counters_;
};

}  // namespace msk::viewer
