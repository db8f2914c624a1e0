#pragma once
// What the viewer offers a Foxglove client (the Foxglove WebSocket protocol's channels): the
// wire contract's topics the bridge follows, as plain CDR with their omgidl schemas, and the
// scene channels made from them (recorder/scene.hpp). Each channel keeps the newest message
// of each key (an instance: a muscle, a model part, a scene entity), so a client that joins
// gets the current model and scene, and a slow client is sent the newest message of a key
// rather than every one in between. No DDS and no sockets.
#include <recorder/scene.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace msk::viewer {

/// One advertised channel (the protocol's `advertise` entry).
struct FoxgloveChannel {
  uint32_t id = 0;
  std::string topic;
  std::string type_name;  ///< the schema name, e.g. "msk::FibreSet", "foxglove::SceneUpdate"
  std::string schema;     ///< self-contained OMG IDL
};

/// The newest message of one key of a channel.
struct FoxgloveSlot {
  std::shared_ptr<const std::vector<std::byte>> cdr;  ///< plain CDR, the encapsulation header first
  int64_t receive_ns = 0;                             ///< when the bridge took the sample (ns since the epoch)
};

class FoxgloveChannels {
 public:
  /// Called after a slot changed (on the thread that added the sample).
  using Observer = std::function<void(uint32_t channel, const std::string& key)>;

  /// The channels: the bridge's topics of the wire contract, then the scene channels.
  FoxgloveChannels();

  const std::vector<FoxgloveChannel>& channels() const noexcept { return channels_; }
  /// The channel of `topic`, or none.
  std::optional<uint32_t> channel_of(std::string_view topic) const;

  /// Stores `cdr` (a sample of `type_name` on `topic`) under `key` and the scene messages it
  /// makes, then tells the observer. A topic not advertised is ignored; a sample no scene can
  /// be made of is still stored (its error is returned, for the caller to report).
  std::optional<std::string> add(std::string_view topic, std::string_view type_name, std::vector<std::byte> cdr,
                                 int64_t receive_ns, const std::string& key);
  /// A new model revision: the previous one's parts and bones are forgotten.
  void begin_model();

  /// Every key of `channel` with its newest message (what a new subscriber is sent first).
  std::vector<std::pair<std::string, FoxgloveSlot>> slots(uint32_t channel) const;
  /// The newest message of `key` on `channel`, or none.
  std::optional<FoxgloveSlot> slot(uint32_t channel, const std::string& key) const;
  /// Set before the first add().
  void on_change(Observer observer) { observer_ = std::move(observer); }
  /// Clients connected now (the sessions count themselves). Frames need to be added only
  /// while there is one; the model always, for the clients to come.
  void client_joined() { ++clients_; }
  void client_left() { --clients_; }
  bool has_clients() const noexcept { return clients_ > 0; }

 private:
  void store(uint32_t channel, const std::string& key, std::vector<std::byte> cdr, int64_t receive_ns);

  std::vector<FoxgloveChannel> channels_;
  uint32_t first_scene_channel_ = 0;
  mutable std::mutex mutex_;  // slots_, scene_
  std::vector<std::map<std::string, FoxgloveSlot>> slots_;
  recorder::SceneBuilder scene_;
  Observer observer_;
  std::atomic<int> clients_{0};
};

}  // namespace msk::viewer
