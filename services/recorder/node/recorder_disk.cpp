// The recorder's disk thread and the public Recorder calls.
#include "recorder_state.hpp"

#include <mcap/errors.hpp>

#include <spdlog/spdlog.h>

namespace msk::recorder {

void Recorder::State::add_new_streams(BagWriter& b) const {
  // Streams are numbered in the order the bus thread saw them, so every bag registers them
  // in that order and a stream's id is the same in the recorder, the window and every file.
  while (b.streams() < readers.streams()) b.add_stream(readers.stream(static_cast<uint32_t>(b.streams())));
}

void Recorder::State::fail(const std::string& message) {
  spdlog::error("msk-bag: {}", message);
  {
    std::lock_guard lock(mutex);
    if (!error) error = message;
  }
  bag.reset();
  stopping = true;
  progress.notify_all();
}

void Recorder::State::write_sample(RecordedSample&& s, std::vector<SpareBuffer>& spares) {
  if (paused) {
    ++skipped;
    return;
  }
  if (window) {
    window->push(std::move(s));
  } else if (bag) {
    if (s.stream >= bag->streams()) add_new_streams(*bag);
    const uint32_t stream = s.stream;
    bag->write_owned(s);  // may keep a large sample's buffer, which comes back once on disk
    if (bag->scene_failures() > 0 && scene_failures.exchange(bag->scene_failures()) == 0)
      spdlog::warn("msk-bag: {} (further such samples are counted)", bag->first_scene_error());
    if (s.cdr.capacity() > 0) spares.emplace_back(stream, std::move(s.cdr));
  } else {
    return;
  }
  ++written;
}

void Recorder::State::collect_released(std::vector<SpareBuffer>& spares) {
  if (!bag) return;
  released.clear();
  bag->take_released(released);
  for (mcap::Payload& p : released) spares.emplace_back(p.tag, std::move(p.bytes));
}

void Recorder::State::notify_progress() {
  if (bag) {
    disk_bytes = bag->bytes_written();
    scene_messages = bag->scene_messages();
  }
  wake_waiters();
}

void Recorder::State::wake_waiters() {
  { std::lock_guard lock(mutex); }  // so a waiter between its check and its wait sees the notification
  progress.notify_all();
}

void Recorder::State::act(const DiskCommand& c) {
  using K = DiskCommand::Kind;
  switch (c.kind) {
    case K::pause:
      paused = true;
      break;
    case K::resume:
      paused = false;
      break;
    case K::split:
      if (bag) {
        bag->split();
        std::lock_guard lock(mutex);
        files = bag->files();
      }
      break;
    case K::snapshot: {
      if (!window) {
        spdlog::warn("msk-bag: 'snapshot' ignored: not in snapshot mode");
        break;
      }
      BagOptions o = options.bag;
      o.path = !c.argument.empty() ? std::filesystem::path(c.argument)
                                   : options.bag.path.parent_path() / (options.bag.path.stem().string() + "_snapshot_" +
                                                                       std::to_string(++snapshot_count) + ".mcap");
      o.split_bytes = 0;
      o.split_duration = std::chrono::nanoseconds{0};
      BagWriter snap(o);
      add_new_streams(snap);
      window->write_to(snap);
      snap.close();
      ++snapshots;
      std::lock_guard lock(mutex);
      files.push_back(o.path);
      break;
    }
    case K::stop:
      stopping = true;
      break;
  }
}

void Recorder::State::disk_loop() {
  auto next_flush = std::chrono::steady_clock::now() + options.flush_period;
  try {
    std::vector<QueueItem> items;
    std::vector<SpareBuffer> spares;
    for (;;) {
      // Read before the pop: once the bus thread has ended, an empty pop means nothing is left.
      const bool bus_ended = bus_done;
      if (queue.pop_all(items, std::chrono::milliseconds(50))) {
        // Samples are released in slices, so the bus thread gets buffers back and the queue's
        // cap frees up while a long backlog is written.
        uint64_t bytes = 0;
        size_t n = 0;
        for (QueueItem& item : items) {
          if (auto* s = std::get_if<RecordedSample>(&item)) {
            bytes += s->cdr.size();
            write_sample(std::move(*s), spares);
          } else {
            act(std::get<DiskCommand>(item));
          }
          if (++n % 256 == 0) {
            collect_released(spares);
            queue.release(bytes, spares);
            bytes = 0;
            notify_progress();
          }
        }
        items.clear();
        collect_released(spares);
        queue.release(bytes, spares);
        notify_progress();
      } else if (bus_ended) {
        break;
      }
      if (bag && std::chrono::steady_clock::now() >= next_flush) {
        bag->flush();
        disk_bytes = bag->bytes_written();
        next_flush = std::chrono::steady_clock::now() + options.flush_period;
      }
    }
    if (bag) {
      bag->close();
      disk_bytes = bag->bytes_written();
    }
  } catch (const mcap::DiskFullError& e) {
    fail(std::string("disk full, recording ended: ") + e.what());
  } catch (const std::exception& e) {
    fail(std::string("recording ended: ") + e.what());
  }
  if (bag) {
    std::lock_guard lock(mutex);
    files = bag->files();
  }
  disk_done = true;
  progress.notify_all();
}

Recorder::Recorder(const bus::Participant& participant, RecorderOptions options)
    : s_(std::make_unique<State>(participant, std::move(options))) {
  if (s_->bag) s_->files = s_->bag->files();
  s_->disk_thread = std::thread([this] { s_->disk_loop(); });
  s_->bus_thread = std::thread([this] { s_->bus_loop(); });
}

Recorder::~Recorder() { stop(); }

void Recorder::pause() { s_->queue.push(DiskCommand{.kind = DiskCommand::Kind::pause}); }
void Recorder::resume() { s_->queue.push(DiskCommand{.kind = DiskCommand::Kind::resume}); }
void Recorder::split() { s_->queue.push(DiskCommand{.kind = DiskCommand::Kind::split}); }
void Recorder::snapshot(const std::string& path) {
  s_->queue.push(DiskCommand{.kind = DiskCommand::Kind::snapshot, .argument = path});
}

void Recorder::stop() {
  if (!s_) return;
  s_->stopping = true;
  if (s_->bus_thread.joinable()) s_->bus_thread.join();
  // Samples already taken are still in the queue: the disk thread writes them, then ends.
  if (s_->disk_thread.joinable()) s_->disk_thread.join();
}

RecorderCounters Recorder::counters() const {
  return RecorderCounters{.topics = s_->readers.topics(),
                          .streams = s_->readers.streams(),
                          .matched_writers = s_->readers.matched_writers(),
                          .received = s_->received,
                          .written = s_->written,
                          .skipped_paused = s_->skipped,
                          .dropped = s_->dropped,
                          .queue_bytes = s_->queue.bytes(),
                          .bytes_on_disk = s_->disk_bytes,
                          .snapshots = s_->snapshots,
                          .commands = s_->commands,
                          .scene_messages = s_->scene_messages,
                          .scene_failures = s_->scene_failures,
                          .paused = s_->paused,
                          .stopped = s_->disk_done,
                          .samples_by_topic = s_->readers.samples_by_topic()};
}

std::vector<std::filesystem::path> Recorder::files() const {
  std::lock_guard lock(s_->mutex);
  return s_->files;
}

std::optional<std::string> Recorder::error() const {
  std::lock_guard lock(s_->mutex);
  return s_->error;
}

bool Recorder::wait_for_written(uint64_t n, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(s_->mutex);
  return s_->progress.wait_for(lock, timeout, [&] { return s_->written >= n || s_->disk_done; }) && s_->written >= n;
}

bool Recorder::wait_for_topics(uint64_t n, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(s_->mutex);
  return s_->progress.wait_for(lock, timeout, [&] { return s_->readers.topics() >= n; });
}

}  // namespace msk::recorder
