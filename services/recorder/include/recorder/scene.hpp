#pragma once
/// \file Foxglove's 3D scene made from recorded samples: each sample of the wire contract that
/// shows something becomes a message of one of the scene channels (foxglove::SceneUpdate for
/// bones, deformed muscles, fibres, lines of action and markers; foxglove::FrameTransforms for
/// the region poses; msk::FrameSeries with the numbers for Foxglove's Plot panel). Used at
/// record time (`msk-bag record --foxglove-scene`), after it (`msk-bag export-scene`) and by
/// the viewer's Foxglove WebSocket channels. No DDS: samples are serialized CDR.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace msk::wire {
struct LineOfActionPaths;
struct DeformedMesh;
struct FibreSet;
}  // namespace msk::wire

namespace msk::recorder {

/// One scene channel: its topic, its schema's type name and the self-contained OMG IDL.
struct SceneChannel {
  std::string topic;
  std::string type_name;
  std::string_view schema;
};

/// The scene channels; SceneMessage::channel indexes this list.
std::span<const SceneChannel> scene_channels();

/// The schema text of a scene type (e.g. "foxglove::SceneUpdate"), or none when `type_name`
/// is not one.
std::optional<std::string_view> scene_schema(std::string_view type_name);

/// One message of a scene channel, serialized as plain CDR.
struct SceneMessage {
  size_t channel = 0;
  std::vector<std::byte> cdr;
  /// What it shows, for a live client that only needs the newest of each: the entity id on
  /// foxglove/scene ("muscles/glut_max"), "world" on foxglove/transforms, "topic instance" on
  /// foxglove/series.
  std::string key;
};

/// What a scene needs from the model (part meshes, muscles, joints, marker names) is kept from
/// the model samples fed to it, so it must see them before the frames they shape (a recording
/// holds them first: model topics are transient local).
class SceneBuilder {
 public:
  /// The scene messages the sample `cdr` of type `type_name` (received at `receive_ns`, ns
  /// since the epoch) makes: none for a type that shows nothing, or a deformed mesh whose
  /// part is not known yet. \throws cdr::CdrError when the bytes are not a `type_name`.
  std::vector<SceneMessage> add(std::string_view type_name, std::span<const std::byte> cdr, int64_t receive_ns);

 private:
  std::vector<SceneMessage> lines_of(const msk::wire::LineOfActionPaths& paths, int64_t receive_ns) const;
  std::vector<SceneMessage> muscle_of(const msk::wire::DeformedMesh& mesh, int64_t receive_ns) const;
  std::vector<SceneMessage> fibres_of(const msk::wire::FibreSet& fibres, int64_t receive_ns) const;
  /// The index of `muscle` in the model's list (its colour), 0 when it is not listed.
  size_t muscle_index(const std::string& muscle) const;

  struct Part {
    int kind = 0;  ///< msk::PartKind
    std::string region;
    std::vector<uint32_t> triangles;
  };
  std::vector<std::string> muscles_;                             // ModelInfo order: the colour index
  std::map<std::string, std::string> mesh_of_muscle_;            // muscle -> mesh part
  std::map<std::string, Part> parts_;                            // mesh part -> topology
  std::map<std::string, std::vector<std::string>> coordinates_;  // joint -> its coordinate names
  std::vector<std::string> marker_names_;
};

}  // namespace msk::recorder
