#pragma once
// Shared by the MCAP tests and tools (no gtest here): deterministic sample messages, a file
// written from them and the messages read back through Reader or scan.
#include <mcap/reader.hpp>
#include <mcap/writer.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcap_test {

/// A message as the tests write and expect it back, with its channel's topic.
struct Sample {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;
  uint64_t publish_time = 0;
  std::vector<std::byte> data;
  std::string topic;
  bool operator==(const Sample&) const = default;
};

inline std::string topic_of(size_t channel) { return "/msk/topic" + std::to_string(channel); }

/// `n` messages over `channels` channels with random payloads of 0..max_payload bytes and log
/// times that mostly increase (a few go back, as receive times from several writers do).
inline std::vector<Sample> make_samples(size_t n, size_t channels, uint32_t seed, size_t max_payload = 200) {
  std::mt19937 rng(seed);
  std::vector<Sample> out;
  uint64_t t = 1'000'000'000;
  for (size_t i = 0; i < n; ++i) {
    Sample s;
    s.channel_id = static_cast<uint16_t>(rng() % channels);
    s.sequence = static_cast<uint32_t>(i * 7 + 3);
    t += rng() % 5'000'000;
    s.log_time = (rng() % 10 == 0 && t > 2'000'000) ? t - 2'000'000 : t;
    s.publish_time = s.log_time - rng() % 1000;
    s.data.resize(rng() % (max_payload + 1));
    for (auto& b : s.data) b = std::byte(static_cast<uint8_t>(rng()));
    s.topic = topic_of(s.channel_id);
    out.push_back(std::move(s));
  }
  return out;
}

/// Writes two schemas, `channels` channels (channel i of schema 1 + i % 2, with metadata) and
/// `samples` to `file`; closes it unless `close` is false (then the writer is returned open).
inline mcap::Writer write_samples(const std::filesystem::path& file, const mcap::WriterOptions& options,
                                  const std::vector<Sample>& samples, size_t channels, bool close = true) {
  mcap::Writer w(file, options);
  const std::string idl_a = "module msk { struct A { long x; }; };";
  const std::string idl_b = "module msk { struct B { double y; }; };";
  const auto bytes = [](const std::string& s) { return std::as_bytes(std::span(s.data(), s.size())); };
  bool ids_ok =
      w.add_schema("msk::A", "omgidl", bytes(idl_a)) == 1 && w.add_schema("msk::B", "omgidl", bytes(idl_b)) == 2;
  for (size_t c = 0; c < channels; ++c) {
    ids_ok = ids_ok &&
             w.add_channel(static_cast<uint16_t>(1 + c % 2), topic_of(c), "cdr", {{"index", std::to_string(c)}}) == c;
  }
  if (!ids_ok) throw std::logic_error("mcap::Writer did not number schemas from 1 and channels from 0");
  for (const Sample& s : samples) w.write({s.channel_id, s.sequence, s.log_time, s.publish_time, s.data});
  if (close) w.close();
  return w;
}

inline Sample to_sample(const mcap::Channel& c, const mcap::Message& m) {
  return {m.channel_id, m.sequence, m.log_time, m.publish_time, m.data, c.topic};
}

/// Every message of a closed file, through Reader.
inline std::vector<Sample> read_all(const std::filesystem::path& file) {
  std::vector<Sample> out;
  mcap::Reader(file).for_each_message(
      [&](const mcap::Channel& c, const mcap::Message& m) { out.push_back(to_sample(c, m)); });
  return out;
}

/// Every message scan delivers, and its report.
inline std::vector<Sample> scan_all(const std::filesystem::path& file, mcap::ScanReport* report = nullptr) {
  std::vector<Sample> out;
  mcap::ScanReport r =
      mcap::scan(file, [&](const mcap::Channel& c, const mcap::Message& m) { out.push_back(to_sample(c, m)); });
  if (report) *report = std::move(r);
  return out;
}

inline std::vector<char> read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::filesystem::path& file, const char* data, size_t size) {
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(data, static_cast<std::streamsize>(size));
}

/// "none", "lz4" or "zstd" (for test names).
inline std::string name_of(mcap::Compression c) {
  return c == mcap::Compression::none ? "none" : mcap::compression_name(c);
}

}  // namespace mcap_test

namespace mcap {
/// Test output names a compression (gtest finds this by argument-dependent lookup).
inline void PrintTo(Compression c, std::ostream* os) { *os << mcap_test::name_of(c); }
}  // namespace mcap
