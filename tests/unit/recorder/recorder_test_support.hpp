#pragma once
// Shared by the recorder unit tests (no gtest here): streams of wire types, deterministic
// payloads, samples written through a BagWriter and read back with read_recording.
#include <recorder/bag_writer.hpp>
#include <recorder/recording.hpp>
#include <recorder/stream.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace recorder_test {

/// A writer GUID whose bytes are seed, seed + 1, ... (zero GUID for seed 0).
inline bus::WriterGuid guid(uint8_t seed) {
  bus::WriterGuid g;
  if (seed == 0) return g;
  for (size_t i = 0; i < g.bytes.size(); ++i) g.bytes[i] = static_cast<uint8_t>(seed + i * 17);
  return g;
}

/// A stream of `type` on `topic` from writer `guid(seed)`, reliable volatile keep-last 8.
inline msk::recorder::StreamInfo stream(const std::string& topic, const std::string& type, uint8_t seed = 1) {
  return {
      .topic = topic,
      .type_name = type,
      .writer = guid(seed),
      .qos = {.reliability = bus::Reliability::reliable, .durability = bus::Durability::volatile_, .history_depth = 8},
      .dds_sequence = false};
}

/// `n` bytes that depend on `seed` (a CDR header first, as a real sample has).
inline std::vector<std::byte> payload(size_t n, uint32_t seed) {
  std::vector<std::byte> out(n);
  uint32_t x = seed * 2654435761u + 12345u;
  for (size_t i = 0; i < n; ++i) {
    x = x * 1103515245u + 12345u;
    out[i] = std::byte(static_cast<uint8_t>(x >> 16));
  }
  if (n >= 4) {
    out[0] = out[2] = out[3] = std::byte{0};
    out[1] = std::byte{1};  // CDR little-endian
  }
  return out;
}

/// A sample of stream `id` received at `receive_ns`, sent 1 ms before, of `n` payload bytes.
inline msk::recorder::RecordedSample sample(uint32_t id, int64_t receive_ns, uint32_t sequence, size_t n = 64) {
  return {.stream = id,
          .receive_ns = receive_ns,
          .source_ns = receive_ns - 1'000'000,
          .sequence = sequence,
          .cdr = payload(n, sequence * 31u + id)};
}

/// A sample read back: its stream (id and topic) and the message fields.
struct ReadSample {
  uint32_t stream_id = 0;
  std::string topic;
  int64_t receive_ns = 0, source_ns = 0;
  uint32_t sequence = 0;
  std::vector<std::byte> cdr;
};

/// Every sample of `files` through read_recording; notes go to `notes` when given.
inline std::vector<ReadSample> read_all(const std::vector<std::filesystem::path>& files,
                                        msk::recorder::RecordingIndex* index = nullptr,
                                        std::vector<std::string>* notes = nullptr) {
  std::vector<ReadSample> out;
  auto idx = msk::recorder::read_recording(
      files,
      [&](const msk::recorder::PlaybackSample& s) {
        out.push_back({s.stream_id, s.stream->topic, static_cast<int64_t>(s.message->log_time),
                       static_cast<int64_t>(s.message->publish_time), s.message->sequence, s.message->data});
        return true;
      },
      [&](const std::string& note) {
        if (notes) notes->push_back(note);
      });
  if (index) *index = std::move(idx);
  return out;
}

inline std::vector<char> read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::filesystem::path& file, const std::vector<char>& bytes, size_t size) {
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(size));
}

}  // namespace recorder_test
