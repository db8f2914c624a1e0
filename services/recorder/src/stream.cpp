#include <recorder/stream.hpp>

#include <bus/type_support.hpp>

#include <charconv>
#include <set>
#include <sstream>

namespace msk::recorder {
namespace {

const char* reliability_name(bus::Reliability r) {
  return r == bus::Reliability::reliable ? "reliable" : "best_effort";
}
const char* durability_name(bus::Durability d) {
  return d == bus::Durability::transient_local ? "transient_local" : "volatile";
}

std::string history_text(int32_t depth) {
  if (depth < 0) return "unknown";
  if (depth == 0) return "keep_all";
  return "keep_last " + std::to_string(depth);
}

/// Parses "xxxxxxxx.xxxxxxxx.xxxxxxxx.xxxxxxxx" (WriterGuid::to_string); false when malformed.
bool parse_guid(const std::string& text, bus::WriterGuid& guid) {
  std::string hex;
  for (char c : text)
    if (c != '.') hex.push_back(c);
  if (hex.size() != 32) return false;
  for (size_t i = 0; i < 16; ++i) {
    unsigned v = 0;
    const auto r = std::from_chars(hex.data() + 2 * i, hex.data() + 2 * i + 2, v, 16);
    if (r.ec != std::errc() || r.ptr != hex.data() + 2 * i + 2) return false;
    guid.bytes[i] = static_cast<uint8_t>(v);
  }
  return true;
}

const std::string& required(const mcap::Channel& c, const std::string& key) {
  const auto it = c.metadata.find(key);
  if (it == c.metadata.end())
    throw RecorderError("channel " + std::to_string(c.id) + " ('" + c.topic + "') has no metadata '" + key + "'");
  return it->second;
}

[[noreturn]] void bad(const mcap::Channel& c, const std::string& key, const std::string& value) {
  throw RecorderError("channel " + std::to_string(c.id) + " ('" + c.topic + "'): metadata " + key + " = '" + value +
                      "' does not parse");
}

int32_t parse_history(const mcap::Channel& c, const std::string& text) {
  if (text == "unknown") return -1;
  if (text == "keep_all") return 0;
  int32_t depth = 0;
  if (text.rfind("keep_last ", 0) == 0) {
    const char* b = text.data() + 10;
    const char* e = text.data() + text.size();
    const auto r = std::from_chars(b, e, depth);
    if (r.ec == std::errc() && r.ptr == e && depth > 0) return depth;
  }
  bad(c, "dds.history", text);
}

/// Appends `file`'s text with its includes inlined first (each file once) and no
/// preprocessor line: the MCAP registry's omgidl schema is one IDL text without directives
/// (Foxglove's parser stops at the include guards).
void inline_file(const std::string& file, std::set<std::string>& done, std::string& out) {
  if (!done.insert(file).second) return;
  const std::string_view text = bus::idl_file_text(file);
  if (text.empty()) return;
  std::istringstream in{std::string(text)};
  std::string line, body;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] != '#') {
      body += line + '\n';
      continue;
    }
    const auto inc = line.find("#include \"");
    if (inc == first) {
      const auto end = line.find('"', inc + 10);
      if (end != std::string::npos) inline_file(line.substr(inc + 10, end - inc - 10), done, out);
    }
  }
  out += "// " + file + "\n" + body;
}

}  // namespace

std::map<std::string, std::string> channel_metadata(const StreamInfo& s) {
  return {
      {"dds.type", s.type_name},
      {"dds.writer", s.writer.to_string()},
      {"dds.reliability", reliability_name(s.qos.reliability)},
      {"dds.durability", durability_name(s.qos.durability)},
      {"dds.history", history_text(s.qos.history_depth)},
      {"dds.ownership", s.qos.ownership == bus::Ownership::exclusive ? "exclusive" : "shared"},
      {"dds.sequence", s.dds_sequence ? "dds" : "recorder"},
  };
}

StreamInfo stream_from_channel(const mcap::Channel& c, const std::string& type_name) {
  StreamInfo s{.topic = c.topic, .type_name = type_name};
  if (const auto it = c.metadata.find("dds.type"); it != c.metadata.end() && !it->second.empty())
    s.type_name = it->second;
  if (s.type_name.empty()) throw RecorderError("channel " + std::to_string(c.id) + " ('" + c.topic + "') has no type");
  const std::string& guid = required(c, "dds.writer");
  if (!parse_guid(guid, s.writer)) bad(c, "dds.writer", guid);
  const std::string& rel = required(c, "dds.reliability");
  if (rel != "reliable" && rel != "best_effort") bad(c, "dds.reliability", rel);
  s.qos.reliability = rel == "reliable" ? bus::Reliability::reliable : bus::Reliability::best_effort;
  const std::string& dur = required(c, "dds.durability");
  if (dur != "volatile" && dur != "transient_local") bad(c, "dds.durability", dur);
  s.qos.durability = dur == "volatile" ? bus::Durability::volatile_ : bus::Durability::transient_local;
  s.qos.history_depth = parse_history(c, required(c, "dds.history"));
  // Absent in recordings made before ownership was recorded: shared, as every writer was then.
  if (const auto own = c.metadata.find("dds.ownership"); own != c.metadata.end()) {
    if (own->second != "shared" && own->second != "exclusive") bad(c, "dds.ownership", own->second);
    s.qos.ownership = own->second == "exclusive" ? bus::Ownership::exclusive : bus::Ownership::shared;
  }
  const auto seq = c.metadata.find("dds.sequence");
  s.dds_sequence = seq != c.metadata.end() && seq->second == "dds";
  return s;
}

std::string self_contained_idl(const bus::TypeSupport& type) {
  std::set<std::string> done;
  std::string out;
  inline_file(type.idl_file, done, out);
  return out;
}

bus::QosSettings playback_qos(const StreamInfo& stream) {
  bus::QosSettings q = stream.qos;
  // A volatile stream's history only buffers for retransmission: keep-all loses nothing. A
  // transient-local one's is what a late joiner gets, so it is kept (1 when unknown).
  if (q.durability == bus::Durability::volatile_)
    q.history_depth = 0;
  else if (q.history_depth < 0)
    q.history_depth = 1;
  q.liveliness_lease = std::chrono::milliseconds{0};
  q.ownership_strength = 0;
  // A reliable volatile stream is a frame stream: replayed keep-all, its writes wait for a slow
  // reader (the lossless mode), with the ownership kind of the pipeline it is replayed into
  // (the player's participant), whatever the recording's was.
  q.frame_stream = q.reliability == bus::Reliability::reliable && q.durability == bus::Durability::volatile_;
  return q;
}

}  // namespace msk::recorder
