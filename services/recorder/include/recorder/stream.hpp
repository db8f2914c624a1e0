#pragma once
/// \file One recorded stream: the samples of one topic from one data writer, with the
/// writer's identity and QoS, and how a stream is stored as an MCAP channel and schema.
#include <bus/qos.hpp>
#include <bus/sample_info.hpp>
#include <bus/type_support.hpp>
#include <mcap/records.hpp>

#include <map>
#include <stdexcept>
#include <string>

namespace msk::recorder {

/// A recording or playback request that cannot be carried out (bad option, bad metadata).
class RecorderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A topic's samples from one writer, as recorded.
struct StreamInfo {
  std::string topic;
  std::string type_name;   ///< IDL scoped name, e.g. "msk::MeshPart"
  bus::WriterGuid writer;  ///< zero when the vendor could not tell
  /// The writer's announced reliability and durability; history_depth as announced (0 keep-all),
  /// or -1 when discovery did not carry it.
  bus::QosSettings qos;
  /// Whether MCAP sequence numbers are the writer's DDS sequence numbers (else the
  /// recorder's own count of the stream's samples, from 1).
  bool dds_sequence = false;
};

/// The MCAP schema encoding and message encoding of every stream.
inline constexpr const char* schema_encoding = "omgidl";
inline constexpr const char* message_encoding = "cdr";

/// The channel metadata that stores a stream's type, writer and QoS ("dds.type", "dds.writer",
/// "dds.reliability", "dds.durability", "dds.history", "dds.ownership", "dds.sequence").
std::map<std::string, std::string> channel_metadata(const StreamInfo& stream);

/// The stream a recorded channel describes. `type_name` is its schema's name.
/// \throws RecorderError naming the channel for metadata that does not parse.
StreamInfo stream_from_channel(const mcap::Channel& channel, const std::string& type_name);

/// The IDL text of `type`'s file with every `#include "x.idl"` of the wire contract inlined
/// (each file once) and no preprocessor line (include guards), so the schema stands alone
/// as the MCAP registry's omgidl encoding asks and Foxglove's parser reads it.
std::string self_contained_idl(const bus::TypeSupport& type);

/// The QoS a player writes a recorded stream with: the recorded reliability and durability;
/// keep-all for volatile streams (nothing dropped on replay); for transient-local streams the
/// recorded history, keep-last 1 when unknown (what late joiners get).
bus::QosSettings playback_qos(const StreamInfo& stream);

}  // namespace msk::recorder
