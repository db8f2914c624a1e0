#pragma once
/// \file The samples the recorder bench records: DeformedMesh (~540 KB) and MarkerFrame
/// (~1 KB) with plausible coordinates (metres, noisy mantissas: compressible as real data
/// would be, not as constant fill), and their CDR as the bus produces it.
#include <bus/qos.hpp>
#include <bus/type_support.hpp>
#include <bus/untyped.hpp>
#include <bus/writer.hpp>
#include <wire/types.hpp>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace bench {

using Bytes = std::vector<std::byte>;

/// A muscle mesh of `vertices` vertices at frame `frame` (a deformed ellipsoid, metres).
msk::wire::DeformedMesh mesh_sample(uint64_t frame, size_t vertices);

/// A frame of `markers` markers at frame `frame` (positions in metres, a few invalid).
msk::wire::MarkerFrame marker_frame(uint64_t frame, size_t markers);

/// The QoS of every bench stream: reliable, volatile, keep-all (nothing dropped).
inline bus::QosSettings bench_qos() { return bus::keep_all(bus::qos_for(bus::QosProfile::stream)); }

/// The CDR of `samples` (encapsulation header included) as it travels: each is written by a
/// typed writer in `source` and taken by an untyped reader in `sink` on `topic`.
/// \throws std::runtime_error when the endpoints do not match or a sample does not arrive.
template <class T>
std::vector<Bytes> serialize_via_bus(const bus::Participant& source, const bus::Participant& sink,
                                     const std::string& topic, const std::vector<T>& samples) {
  const auto timeout = std::chrono::seconds(10);
  bus::UntypedReader reader(sink, topic, bus::type_support<T>().type_name, bench_qos());
  bus::Writer<T> writer(source, topic, bench_qos());
  if (!writer.wait_for_matched(1, timeout) || !reader.wait_for_matched(1, timeout))
    throw std::runtime_error("serializing on " + topic + ": the writer and reader did not match");
  std::vector<Bytes> out;
  out.reserve(samples.size());
  for (const T& s : samples) {  // one at a time: a Fast DDS keep-all history holds 400 per instance
    writer.write(s);
    auto taken = reader.take(std::chrono::duration_cast<std::chrono::milliseconds>(timeout));
    if (!taken) throw std::runtime_error("serializing on " + topic + ": a sample did not arrive");
    out.push_back(std::move(taken->cdr));
  }
  return out;
}

}  // namespace bench
