#include <viewer_node/foxglove_channels.hpp>

#include <bus/topics.hpp>
#include <bus/type_support.hpp>
#include <cdr/stream.hpp>
#include <model_bus/model_bus.hpp>
#include <recorder/stream.hpp>

#include <array>
#include <utility>

namespace msk::viewer {
namespace {

/// The topics the bridge follows, with their types: the model, the marker set and the frames.
constexpr std::array<std::pair<const char*, const char*>, 12> kTopics{{
    {model::topics::info, "msk::ModelInfo"},
    {model::topics::regions, "msk::BodyRegion"},
    {model::topics::meshes, "msk::MeshPart"},
    {model::topics::joints, "msk::JointDefinition"},
    {model::topics::muscles, "msk::MuscleDefinition"},
    {bus::topics::marker_set, "msk::MarkerSet"},
    {bus::topics::markers, "msk::MarkerFrame"},
    {bus::topics::regions, "msk::RegionPoses"},
    {bus::topics::joints, "msk::JointCentres"},
    {bus::topics::lines, "msk::LineOfActionPaths"},
    {bus::topics::meshes, "msk::DeformedMesh"},
    {bus::topics::fibres, "msk::FibreSet"},
}};

bool is_model_topic(std::string_view topic) { return topic.starts_with("model/"); }

}  // namespace

// The bus channels come first, one per kTopics entry; the scene channels follow.
FoxgloveChannels::FoxgloveChannels() : first_scene_channel_(static_cast<uint32_t>(kTopics.size())) {
  for (const auto& [topic, type] : kTopics) {
    const auto id = static_cast<uint32_t>(channels_.size() + 1);  // 0 is not a channel id for some clients
    channels_.push_back({id, topic, type, recorder::self_contained_idl(*bus::find_type_support(type))});
  }
  for (const auto& c : recorder::scene_channels())
    channels_.push_back({static_cast<uint32_t>(channels_.size() + 1), c.topic, c.type_name, std::string(c.schema)});
  slots_.resize(channels_.size());
}

std::optional<uint32_t> FoxgloveChannels::channel_of(std::string_view topic) const {
  for (const auto& c : channels_)
    if (c.topic == topic) return c.id;
  return std::nullopt;
}

void FoxgloveChannels::store(uint32_t channel, const std::string& key, std::vector<std::byte> cdr, int64_t receive_ns) {
  slots_[channel - 1][key] = {std::make_shared<const std::vector<std::byte>>(std::move(cdr)), receive_ns};
}

std::optional<std::string> FoxgloveChannels::add(std::string_view topic, std::string_view type_name,
                                                 std::vector<std::byte> cdr, int64_t receive_ns,
                                                 const std::string& key) {
  const auto channel = channel_of(topic);
  if (!channel) return std::nullopt;
  std::vector<std::pair<uint32_t, std::string>> changed;
  std::optional<std::string> error;
  {
    std::lock_guard lock(mutex_);
    std::vector<recorder::SceneMessage> scene;
    try {
      scene = scene_.add(type_name, cdr, receive_ns);
    } catch (const cdr::CdrError& e) {
      error = std::string(topic) + ": no scene: " + e.what();
    }
    store(*channel, key, std::move(cdr), receive_ns);
    changed.emplace_back(*channel, key);
    for (auto& m : scene) {
      const auto id = static_cast<uint32_t>(first_scene_channel_ + m.channel + 1);
      store(id, m.key, std::move(m.cdr), receive_ns);
      changed.emplace_back(id, std::move(m.key));
    }
  }
  if (observer_)
    for (const auto& [c, k] : changed) observer_(c, k);
  return error;
}

void FoxgloveChannels::begin_model() {
  std::lock_guard lock(mutex_);
  for (const auto& c : channels_)
    if (is_model_topic(c.topic)) slots_[c.id - 1].clear();
  auto& scene = slots_[first_scene_channel_];  // foxglove/scene, the first scene channel
  std::erase_if(scene, [](const auto& kv) { return kv.first.starts_with("bones/"); });
}

std::vector<std::pair<std::string, FoxgloveSlot>> FoxgloveChannels::slots(uint32_t channel) const {
  std::lock_guard lock(mutex_);
  if (channel == 0 || channel > slots_.size()) return {};
  return {slots_[channel - 1].begin(), slots_[channel - 1].end()};
}

std::optional<FoxgloveSlot> FoxgloveChannels::slot(uint32_t channel, const std::string& key) const {
  std::lock_guard lock(mutex_);
  if (channel == 0 || channel > slots_.size()) return std::nullopt;
  const auto it = slots_[channel - 1].find(key);
  if (it == slots_[channel - 1].end()) return std::nullopt;
  return it->second;
}

}  // namespace msk::viewer
