// The scene: the model message, the newest items, and composing each browser's next message.
#include "scene_item.hpp"

#include <bus/sample_info.hpp>

#include <algorithm>

namespace msk::viewer {

const char* to_string(InputProblem problem) noexcept {
  switch (problem) {
    case InputProblem::no_model:
      return "no model";
    case InputProblem::stale_revision:
      return "stale revision";
    case InputProblem::unknown_muscle:
      return "unknown muscle";
    case InputProblem::bad_sample:
      return "bad sample";
  }
  return "?";
}

void Scene::set_model(const model::PatientModel& model) {
  std::lock_guard lock(mutex_);
  model_ = std::make_shared<const model::PatientModel>(model);
  items_.clear();
  ++counters_.models;
  encode_model();
}

void Scene::set_marker_names(std::vector<std::string> names) {
  std::lock_guard lock(mutex_);
  if (names == marker_names_) return;
  marker_names_ = std::move(names);
  // Marker frames of the old list no longer fit.
  items_.erase("markers");
  if (model_) encode_model();
}

void Scene::count_refused(InputProblem problem) {
  std::lock_guard lock(mutex_);
  ++counters_.refused[problem];
}

void Scene::store(const std::string& key, Item item) {
  // Called under the lock.
  const auto it = items_.find(key);
  item.updates = it == items_.end() ? 1 : it->second->updates + 1;
  items_[key] = std::make_shared<const Item>(std::move(item));
  ++counters_.applied;
  ++version_;
}

void Scene::check_header(const char* topic, const std::string& subject, const std::string& what,
                         const msk::wire::FrameHeader& header) const {
  const auto name = std::string(topic) + " sample " + (what.empty() ? "" : what + " ") + "of frame " +
                    std::to_string(header.frame_index);
  if (!model_) throw InputError(InputProblem::no_model, name + ": no model yet");
  if (subject != model_->subject)
    throw InputError(InputProblem::stale_revision,
                     name + ": subject '" + subject + "', the model followed is '" + model_->subject + "'");
  if (header.model_revision != model_->revision)
    throw InputError(InputProblem::stale_revision, name + ": computed against model revision " +
                                                       std::to_string(header.model_revision) + ", the model is at " +
                                                       std::to_string(model_->revision));
}

const model::MeshPart& Scene::muscle_mesh(const char* topic, const std::string& muscle, const std::string& what) const {
  const auto* m = model_->find_muscle(muscle);
  if (!m)
    throw InputError(InputProblem::unknown_muscle,
                     std::string(topic) + " sample " + what + ": the model has no muscle '" + muscle + "'");
  const auto* mesh = model_->find_mesh(m->mesh_part);
  if (!mesh)
    throw InputError(InputProblem::unknown_muscle,
                     std::string(topic) + " sample " + what + ": muscle '" + muscle + "' has no mesh in the model");
  return *mesh;
}

std::optional<OutgoingMessage> Scene::next_message(ClientCursor& cursor) const {
  std::vector<std::pair<std::string, std::shared_ptr<const Item>>> changed;
  uint32_t revision = 0;
  uint64_t skipped = 0;
  {
    // The model check and the items are read under one lock: a frame never carries items of
    // a model revision this browser has not been sent.
    std::lock_guard lock(mutex_);
    if (!model_message_) return std::nullopt;
    if (cursor.model_generation != model_generation_) {
      cursor.model_generation = model_generation_;
      cursor.sent.clear();
      return OutgoingMessage{.bytes = model_message_, .model = true};
    }
    if (cursor.paused) return std::nullopt;
    revision = model_->revision;
    for (const auto& [key, item] : items_) {
      auto& sent = cursor.sent[key];
      if (item->updates == sent) continue;
      if (sent != 0 && item->updates > sent + 1) skipped += item->updates - sent - 1;
      sent = item->updates;
      changed.emplace_back(key, item);
    }
  }
  if (changed.empty()) return std::nullopt;
  return OutgoingMessage{.bytes = compose_frame(changed, revision, skipped)};
}

std::shared_ptr<const std::string> Scene::compose_frame(
    const std::vector<std::pair<std::string, std::shared_ptr<const Item>>>& changed, uint32_t revision,
    uint64_t skipped) {
  // The items are immutable once stored, so the message is built outside the lock.
  MessageBuilder builder;
  nlohmann::json header = {{"type", "frame"}, {"revision", revision}};
  uint64_t frame = 0;
  double newest = 0;
  for (const auto& [key, item] : changed) {
    nlohmann::json meta = item->meta;
    for (const auto& [where, array] : item->arrays) meta[where] = builder.add(array);
    const auto slash = key.find('/');
    if (slash == std::string::npos)
      header[key] = std::move(meta);
    else
      header[key.substr(0, slash)].push_back(std::move(meta));
    if (item->source_stamp_ms >= newest) {
      newest = item->source_stamp_ms;
      frame = item->frame;
    }
  }
  header["frame"] = frame;
  header["source_stamp_ms"] = newest;
  header["skipped"] = skipped;
  header["sent_ms"] = stamp_ms(bus::now_ns());
  return std::make_shared<const std::string>(builder.finish(header));
}

uint64_t Scene::version() const {
  std::lock_guard lock(mutex_);
  return version_;
}

std::optional<uint64_t> Scene::frame_of(const std::string& key) const {
  std::lock_guard lock(mutex_);
  const auto it = items_.find(key);
  if (it == items_.end()) return std::nullopt;
  return it->second->frame;
}

uint32_t Scene::revision() const {
  std::lock_guard lock(mutex_);
  return model_ ? model_->revision : 0;
}

SceneCounters Scene::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

}  // namespace msk::viewer
