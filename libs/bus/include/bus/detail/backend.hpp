#pragma once
/// \file The interface each vendor backend implements. Application code uses the typed
/// wrappers in writer.hpp / reader.hpp / untyped.hpp instead.
#include <bus/detail/signal.hpp>
#include <bus/qos.hpp>
#include <bus/sample_info.hpp>
#include <bus/type_support.hpp>
#include <bus/vendor.hpp>

#include <array>
#include <chrono>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace bus {

/// A topic seen on the domain (from any participant, local or remote).
struct DiscoveredTopic {
  std::string topic;
  std::string type_name;
  bool operator==(const DiscoveredTopic&) const = default;
};

/// A data writer seen on the domain, with the QoS it announced (what a recorder stores and
/// a player reproduces).
struct DiscoveredWriter {
  std::string topic;
  std::string type_name;
  WriterGuid guid;
  Reliability reliability = Reliability::reliable;
  Durability durability = Durability::volatile_;
  /// Keep-last depth the writer announced; 0 keep-all; -1 when discovery does not carry it
  /// (Fast DDS never announces history, Cyclone does).
  int32_t history_depth = -1;
  Ownership ownership = Ownership::shared;
  int32_t ownership_strength = 0;
};

namespace detail {

/// How an endpoint exchanges samples: through the generated type (typed) or as CDR bytes.
enum class EndpointMode { typed, serialized };

/// What writers and readers share: how many endpoints of the other side are matched, and a
/// signal raised when that may have changed.
class EndpointBackend {
 public:
  virtual ~EndpointBackend() = default;
  virtual size_t matched_count() const = 0;
  /// Raised whenever matched_count() may have changed (from the vendor's listener).
  const std::shared_ptr<Signal>& matched_signal() const { return matched_; }

 protected:
  std::shared_ptr<Signal> matched_ = std::make_shared<Signal>();
};

/// Waits until `endpoint` has at least `n` matched endpoints or `timeout` passes; true if it has.
bool wait_for_matched(const EndpointBackend& endpoint, size_t n, std::chrono::milliseconds timeout);

class WriterBackend : public EndpointBackend {
 public:
  /// Writes an application sample (its TypeSupport matches the writer).
  virtual void write(const void* sample, int64_t source_stamp_ns) = 0;
  /// Writes CDR bytes including the 4-byte encapsulation header (serialized mode).
  virtual void write_serialized(std::span<const std::byte> cdr, int64_t source_stamp_ns) = 0;
  /// Waits until every matched reliable reader acknowledged every sample; false on timeout.
  virtual bool wait_for_acknowledgments(std::chrono::milliseconds timeout) = 0;
  /// This writer's RTPS GUID, as the readers that matched it see it.
  virtual WriterGuid guid() const = 0;
};

class ReaderBackend : public EndpointBackend {
 public:
  /// Takes one valid sample into `sample`; false when none is waiting. Never blocks.
  virtual bool take(void* sample, SampleInfo& info) = 0;
  /// Takes one sample's CDR bytes (with encapsulation header); false when none waits.
  virtual bool take_serialized(std::vector<std::byte>& cdr, SampleInfo& info) = 0;
  /// The GUIDs of the writers this reader has matched now (its side of the match).
  virtual std::vector<WriterGuid> matched_writers() const = 0;
  /// Raised whenever data may be available.
  const std::shared_ptr<Signal>& signal() const { return signal_; }

 protected:
  std::shared_ptr<Signal> signal_ = std::make_shared<Signal>();
};

class ParticipantBackend {
 public:
  virtual ~ParticipantBackend() = default;
  virtual std::unique_ptr<WriterBackend> create_writer(const TypeSupport& type, const std::string& topic,
                                                       const QosSettings& qos, EndpointMode mode) = 0;
  virtual std::unique_ptr<ReaderBackend> create_reader(const TypeSupport& type, const std::string& topic,
                                                       const QosSettings& qos, EndpointMode mode) = 0;
  /// Topics of all writers and readers discovered so far.
  virtual std::vector<DiscoveredTopic> discovered_topics() = 0;
  /// Remote data writers discovered so far and still alive (this participant's own excluded).
  virtual std::vector<DiscoveredWriter> discovered_writers() = 0;
  virtual Vendor vendor() const noexcept = 0;
  /// The 12-byte GUID prefix every entity of this participant shares.
  virtual std::array<uint8_t, 12> guid_prefix() const = 0;
  /// Raised whenever discovered_topics() or discovered_writers() may have changed.
  const std::shared_ptr<Signal>& discovery_signal() const { return discovery_; }

 protected:
  std::shared_ptr<Signal> discovery_ = std::make_shared<Signal>();
};

}  // namespace detail
}  // namespace bus
