#include <recorder/frames.hpp>
#include <recorder/recording.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

namespace msk::recorder {
namespace {

/// Key strings before the FrameHeader of each frame stream type (idl/motion, muscle, fibres).
int leading_strings(const std::string& type_name) {
  if (type_name == "msk::MarkerFrame" || type_name == "msk::RegionPoses" || type_name == "msk::JointCentres") return 1;
  if (type_name == "msk::LineOfActionPaths" || type_name == "msk::DeformedMesh" || type_name == "msk::FibreSet")
    return 2;
  return 0;
}

/// Reads XCDR1 primitives after the 4-byte encapsulation header, aligned from its end.
class CdrCursor {
 public:
  explicit CdrCursor(std::span<const std::byte> cdr) : cdr_(cdr) {}
  bool little_endian() const { return cdr_.size() >= 2 && (static_cast<uint8_t>(cdr_[1]) & 1) != 0; }
  template <class T>
  std::optional<T> read() {
    pos_ = 4 + (pos_ - 4 + sizeof(T) - 1) / sizeof(T) * sizeof(T);
    if (pos_ + sizeof(T) > cdr_.size()) return std::nullopt;
    unsigned char b[sizeof(T)];
    std::memcpy(b, cdr_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    T v = 0;
    for (size_t i = 0; i < sizeof(T); ++i) v |= static_cast<T>(b[little_endian() ? i : sizeof(T) - 1 - i]) << (8 * i);
    return v;
  }
  std::optional<std::string> string() {
    const auto n = read<uint32_t>();
    if (!n || *n == 0 || *n > cdr_.size() - pos_) return std::nullopt;
    std::string s(reinterpret_cast<const char*>(cdr_.data() + pos_), *n - 1);  // less the NUL
    pos_ += *n;
    return s;
  }

 private:
  std::span<const std::byte> cdr_;
  size_t pos_ = 4;
};

}  // namespace

std::optional<SampleFrame> sample_frame(const std::string& type_name, std::span<const std::byte> cdr) {
  const int strings = leading_strings(type_name);
  if (strings == 0 || cdr.size() < 4) return std::nullopt;
  CdrCursor c(cdr);
  SampleFrame out;
  for (int k = 0; k < strings; ++k) {
    const auto s = c.string();
    if (!s) return std::nullopt;
    out.instance += (k ? "/" : "") + *s;
  }
  const auto frame = c.read<uint64_t>();
  if (!frame) return std::nullopt;
  out.frame_index = *frame;
  if (const auto stamp = c.read<uint64_t>()) out.source_stamp_ns = static_cast<int64_t>(*stamp);
  return out;
}

uint64_t FrameCoverage::missing_count() const {
  uint64_t n = 0;
  for (const auto& [a, b] : missing) n += b - a + 1;
  return n;
}

FrameLatency summarise_latency(std::vector<double>& latencies_s) {
  FrameLatency l{.samples = latencies_s.size()};
  if (latencies_s.empty()) return l;
  auto rank = [&](double q) {
    const auto k = static_cast<size_t>(std::ceil(q * static_cast<double>(latencies_s.size()))) - 1;
    std::nth_element(latencies_s.begin(), latencies_s.begin() + static_cast<std::ptrdiff_t>(k), latencies_s.end());
    return latencies_s[k];
  };
  l.median_s = rank(0.5);
  l.p99_s = rank(0.99);
  l.max_s = *std::max_element(latencies_s.begin(), latencies_s.end());
  return l;
}

std::map<std::pair<std::string, std::string>, FrameCoverage> frame_coverage(
    const std::vector<std::filesystem::path>& files) {
  struct Seen {
    std::set<uint64_t> frames;
    uint64_t samples = 0;
    std::vector<double> latencies_s;
  };
  std::map<std::pair<std::string, std::string>, Seen> seen;
  read_recording(files, [&](const PlaybackSample& s) {
    if (const auto f = sample_frame(s.stream->type_name, s.message->data)) {
      Seen& k = seen[std::make_pair(s.stream->topic, f->instance)];
      k.frames.insert(f->frame_index);
      ++k.samples;
      if (f->source_stamp_ns)
        k.latencies_s.push_back(static_cast<double>(static_cast<int64_t>(s.message->log_time) - *f->source_stamp_ns) *
                                1e-9);
    }
    return true;
  });
  std::map<std::pair<std::string, std::string>, FrameCoverage> out;
  for (auto& [key, k] : seen) {
    FrameCoverage c{.samples = k.samples, .first = *k.frames.begin(), .last = *k.frames.rbegin()};
    c.latency = summarise_latency(k.latencies_s);
    uint64_t expect = c.first;
    for (uint64_t f : k.frames) {
      if (f > expect) c.missing.emplace_back(expect, f - 1);
      expect = f + 1;
    }
    out[key] = std::move(c);
  }
  return out;
}

}  // namespace msk::recorder
