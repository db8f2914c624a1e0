#pragma once
// Test-only C3D writer: small synthetic files in every processor format (Intel, DEC, MIPS)
// and storage (float, scaled int16), with gaps, analog samples to skip, LABELS2 and the
// long-trial frame-count parameters. Written from the C3D specification independently of the
// reader; it encodes, the reader decodes.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace msk::io::test {

struct SynthC3d {
  uint8_t processor = 84;  // 84 Intel, 85 DEC, 86 MIPS
  bool float_storage = true;
  double scale = 0.1;  // |POINT:SCALE|; int storage quantizes to it
  std::string units = "mm";
  double rate = 100.0;
  int analog_channels = 2;
  int analog_per_frame = 3;
  uint16_t first_frame = 1;
  int frames = 0;
  std::vector<std::string> labels;    // one per point
  size_t labels_per_parameter = 255;  // beyond this LABELS2 is written
  /// frames × points entries: x, y, z (POINT:UNITS) and the residual word (< 0: gap).
  std::vector<std::array<double, 4>> points;
  enum class Frames { int16, float32, saturated_trial, saturated_long } frames_as = Frames::int16;
};

/// Where the writer put things, for tests that corrupt them.
struct BuiltC3d {
  std::vector<uint8_t> bytes;
  std::map<std::string, size_t> record;  // "GROUP:NAME" → record start
  std::map<std::string, size_t> data;    // "GROUP:NAME" → first data byte
  size_t param_start = 512;
  size_t data_start = 0;
};

namespace c3d_writer_detail {

inline void put16(std::vector<uint8_t>& b, size_t at, uint16_t v, uint8_t proc) {
  if (proc == 86) {
    b[at] = static_cast<uint8_t>(v >> 8);
    b[at + 1] = static_cast<uint8_t>(v);
  } else {
    b[at] = static_cast<uint8_t>(v);
    b[at + 1] = static_cast<uint8_t>(v >> 8);
  }
}

/// Encodes a float in the processor's format: IEEE little/big-endian, or VAX F_floating
/// (value = 0.1fff × 2^(e−128), words little-endian, sign/exponent word first).
inline void put_float(std::vector<uint8_t>& b, size_t at, float f, uint8_t proc) {
  if (proc == 85) {
    uint16_t w0 = 0;
    uint16_t w1 = 0;
    if (f != 0.0F) {
      int e = 0;
      const double m = std::frexp(std::fabs(static_cast<double>(f)), &e);      // m in [0.5, 1)
      const auto frac = static_cast<uint32_t>(std::ldexp(m, 24)) & 0x7FFFFFU;  // drop the hidden bit
      w0 = static_cast<uint16_t>((f < 0 ? 0x8000U : 0U) | (static_cast<uint32_t>(e + 128) << 7) | (frac >> 16));
      w1 = static_cast<uint16_t>(frac & 0xFFFFU);
    }
    put16(b, at, w0, 84);
    put16(b, at + 2, w1, 84);
    return;
  }
  uint32_t bits = 0;
  std::memcpy(&bits, &f, 4);
  for (int i = 0; i < 4; ++i) {
    const auto byte = static_cast<uint8_t>(bits >> (8 * i));
    b[at + static_cast<size_t>(proc == 86 ? 3 - i : i)] = byte;
  }
}

struct Params {
  uint8_t proc;
  std::vector<uint8_t> out;  // records, starting at byte 4 of the section
  std::map<std::string, size_t> record, data;
  std::map<int, std::string> group_names;

  void group(int id, const std::string& name) {
    group_names[id] = name;
    const size_t at = out.size();
    out.push_back(static_cast<uint8_t>(name.size()));
    out.push_back(static_cast<uint8_t>(-id));
    out.insert(out.end(), name.begin(), name.end());
    out.resize(out.size() + 2);
    put16(out, at + 2 + name.size(), 3, proc);  // offset word + description length byte
    out.push_back(0);
  }
  /// type −1/1/2/4; `payload` already encoded.
  void param(int id, const std::string& name, int8_t type, const std::vector<uint8_t>& dims,
             const std::vector<uint8_t>& payload, const std::string& group_name) {
    const size_t at = out.size();
    record[group_name + ":" + name] = at;
    out.push_back(static_cast<uint8_t>(name.size()));
    out.push_back(static_cast<uint8_t>(id));
    out.insert(out.end(), name.begin(), name.end());
    const size_t off = out.size();
    out.resize(out.size() + 2);
    out.push_back(static_cast<uint8_t>(type));
    out.push_back(static_cast<uint8_t>(dims.size()));
    out.insert(out.end(), dims.begin(), dims.end());
    data[group_name + ":" + name] = out.size();
    out.insert(out.end(), payload.begin(), payload.end());
    out.push_back(0);  // no description
    put16(out, off, static_cast<uint16_t>(out.size() - off), proc);
  }
  void int16s(int id, const std::string& g, const std::string& name, const std::vector<int>& v, bool array = false) {
    std::vector<uint8_t> p(2 * v.size());
    for (size_t i = 0; i < v.size(); ++i) put16(p, 2 * i, static_cast<uint16_t>(v[i]), proc);
    param(id, name, 2, array ? std::vector<uint8_t>{static_cast<uint8_t>(v.size())} : std::vector<uint8_t>{}, p, g);
  }
  void float1(int id, const std::string& g, const std::string& name, float v) {
    std::vector<uint8_t> p(4);
    put_float(p, 0, v, proc);
    param(id, name, 4, {}, p, g);
  }
  void chars(int id, const std::string& g, const std::string& name, const std::vector<std::string>& s, size_t len) {
    std::vector<uint8_t> p;
    for (const auto& x : s) {
      std::string padded = x;
      padded.resize(len, ' ');
      p.insert(p.end(), padded.begin(), padded.end());
    }
    param(id, name, -1, {static_cast<uint8_t>(len), static_cast<uint8_t>(s.size())}, p, g);
  }
};

}  // namespace c3d_writer_detail

/// Builds the file: header block, parameter blocks, then the frames (points, then analog).
inline BuiltC3d build_c3d(const SynthC3d& s) {
  using namespace c3d_writer_detail;
  const uint8_t proc = s.processor;
  const int points = static_cast<int>(s.labels.size());
  auto make_params = [&](int data_start_block) {
    Params p{proc, {}, {}, {}, {}};
    p.group(1, "POINT");
    p.int16s(1, "POINT", "USED", {points});
    if (s.frames_as == SynthC3d::Frames::float32)
      p.float1(1, "POINT", "FRAMES", static_cast<float>(s.frames));
    else if (s.frames_as == SynthC3d::Frames::int16)
      p.int16s(1, "POINT", "FRAMES", {s.frames});
    else
      p.int16s(1, "POINT", "FRAMES", {65535});
    if (s.frames_as == SynthC3d::Frames::saturated_long)
      p.float1(1, "POINT", "LONG_FRAMES", static_cast<float>(s.frames));
    p.int16s(1, "POINT", "DATA_START", {data_start_block});
    p.float1(1, "POINT", "SCALE", static_cast<float>(s.float_storage ? -s.scale : s.scale));
    p.float1(1, "POINT", "RATE", static_cast<float>(s.rate));
    p.chars(1, "POINT", "UNITS", {s.units}, s.units.size());
    for (size_t first = 0, k = 1; first < s.labels.size(); first += s.labels_per_parameter, ++k) {
      const size_t n = std::min(s.labels_per_parameter, s.labels.size() - first);
      const std::vector<std::string> part(s.labels.begin() + static_cast<long>(first),
                                          s.labels.begin() + static_cast<long>(first + n));
      p.chars(1, "POINT", k == 1 ? "LABELS" : "LABELS" + std::to_string(k), part, 8);
    }
    // ANALOG parameters precede their group record (allowed by the specification).
    p.int16s(2, "ANALOG", "USED", {s.analog_channels});
    p.float1(2, "ANALOG", "RATE", static_cast<float>(s.rate * s.analog_per_frame));
    p.group(2, "ANALOG");
    if (s.frames_as == SynthC3d::Frames::saturated_trial) {
      p.group(3, "TRIAL");
      const int start = s.first_frame;
      const int end = start + s.frames - 1;
      p.int16s(3, "TRIAL", "ACTUAL_START_FIELD", {start & 0xFFFF, start >> 16}, true);
      p.int16s(3, "TRIAL", "ACTUAL_END_FIELD", {end & 0xFFFF, end >> 16}, true);
    }
    p.out.push_back(0);  // end of records
    p.out.push_back(0);
    return p;
  };
  Params probe = make_params(0);
  const size_t param_blocks = (4 + probe.out.size() + 511) / 512;
  const int data_block = static_cast<int>(2 + param_blocks);
  Params p = make_params(data_block);
  const size_t word = s.float_storage ? 4 : 2;
  const size_t frame_bytes =
      (static_cast<size_t>(points) * 4 + static_cast<size_t>(s.analog_channels * s.analog_per_frame)) * word;
  BuiltC3d out;
  out.data_start = static_cast<size_t>(data_block - 1) * 512;
  out.bytes.assign(out.data_start + frame_bytes * static_cast<size_t>(s.frames), 0);
  auto& b = out.bytes;
  b[0] = 2;
  b[1] = 0x50;
  put16(b, 2, static_cast<uint16_t>(points), proc);
  put16(b, 4, static_cast<uint16_t>(s.analog_channels * s.analog_per_frame), proc);
  put16(b, 6, s.first_frame, proc);
  const long last = static_cast<long>(s.first_frame) + s.frames - 1;
  put16(b, 8, static_cast<uint16_t>(last > 65535 ? 65535 : last), proc);
  put_float(b, 12, static_cast<float>(s.float_storage ? -s.scale : s.scale), proc);
  put16(b, 16, static_cast<uint16_t>(data_block), proc);
  put16(b, 18, static_cast<uint16_t>(s.analog_per_frame), proc);
  put_float(b, 20, static_cast<float>(s.rate), proc);
  b[512 + 2] = static_cast<uint8_t>(param_blocks);
  b[512 + 3] = proc;
  std::copy(p.out.begin(), p.out.end(), b.begin() + 512 + 4);
  for (const auto& [k, v] : p.record) out.record[k] = 512 + 4 + v;
  for (const auto& [k, v] : p.data) out.data[k] = 512 + 4 + v;
  for (int f = 0; f < s.frames; ++f) {
    size_t at = out.data_start + static_cast<size_t>(f) * frame_bytes;
    for (int m = 0; m < points; ++m) {
      const auto& pt = s.points[static_cast<size_t>(f * points + m)];
      for (int k = 0; k < 4; ++k, at += word) {
        if (s.float_storage)
          put_float(b, at, static_cast<float>(pt[static_cast<size_t>(k)]), proc);
        else if (k < 3)
          put16(b, at, static_cast<uint16_t>(static_cast<int16_t>(std::lround(pt[static_cast<size_t>(k)] / s.scale))),
                proc);
        else
          put16(b, at, static_cast<uint16_t>(static_cast<int16_t>(pt[3])), proc);
      }
    }
    for (int a = 0; a < s.analog_channels * s.analog_per_frame; ++a, at += word) {
      // Values that would wreck the next frame's points if the reader did not skip them.
      if (s.float_storage)
        put_float(b, at, -1.0e30F, proc);
      else
        put16(b, at, 0x8001, proc);
    }
  }
  return out;
}

}  // namespace msk::io::test
