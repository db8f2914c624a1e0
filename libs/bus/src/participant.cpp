#include "backends.hpp"

#include <bus/errors.hpp>
#include <bus/participant.hpp>
#include <security/check.hpp>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>
#include <utility>

namespace bus {
namespace {

std::string config_from_environment(Vendor vendor) {
  if (const char* file = std::getenv("MSK_DDS_CONFIG"); file != nullptr && *file != '\0') return file;
  const char* dir = std::getenv("MSK_DDS_CONFIG_DIR");
  if (dir == nullptr || *dir == '\0') return {};
  return (std::filesystem::path(dir) / (std::string(to_string(vendor)) + ".xml")).string();
}

// A non-negative whole number from environment variable `name`, at most `max`.
int64_t env_number(const char* name, const char* value, int64_t max) {
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(value, value + std::char_traits<char>::length(value), v);
  if (ec != std::errc() || *end != '\0' || v < 0 || v > max)
    throw ConfigError(std::string(name) + ": '" + value + "' is not a whole number 0.." + std::to_string(max));
  return v;
}

}  // namespace

namespace detail {

void require_readable_file(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in.good()) throw ConfigError(std::string("cannot read ") + what + " '" + path + "'");
  if (std::filesystem::is_directory(path)) throw ConfigError(std::string(what) + " '" + path + "' is a directory");
}

void check_topic_type(const Participant& participant, const std::string& topic, const std::string& type_name) {
  const auto topics = participant.discovered_topics();
  const auto other =
      std::ranges::find_if(topics, [&](const auto& t) { return t.topic == topic && t.type_name != type_name; });
  if (other != topics.end())
    throw TypeMismatchError("topic '" + topic + "' is on the domain with type '" + other->type_name + "', not '" +
                            type_name + "'");
}

const std::shared_ptr<ParticipantBackend>& checked_backend(const Participant& participant, const std::string& topic,
                                                           const std::string& type_name) {
  check_topic_type(participant, topic, type_name);
  return participant.backend();
}

void check_keys(const TypeSupport& type, const void* sample, const std::string& topic) {
  if (type.longest_key == nullptr) return;
  const size_t longest = type.longest_key(sample);
  if (longest > type.max_key_length)
    throw SampleError("sample for '" + topic + "' has a key of " + std::to_string(longest) +
                      " characters; the wire allows at most " + std::to_string(type.max_key_length));
}

bool wait_for_count(const Signal& changed, const std::function<size_t()>& count, size_t n,
                    std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    // The generation is read before the count, so a change between the two wakes the wait.
    const uint64_t seen = changed.generation();
    if (count() >= n) return true;
    if (!changed.wait_past(seen, deadline)) return count() >= n;
  }
}

bool wait_for_matched(const EndpointBackend& endpoint, size_t n, std::chrono::milliseconds timeout) {
  return wait_for_count(*endpoint.matched_signal(), [&endpoint] { return endpoint.matched_count(); }, n, timeout);
}

}  // namespace detail

ParticipantOptions options_from_environment(ParticipantOptions defaults) {
  defaults.vendor = vendor_from_environment(defaults.vendor);
  if (const char* d = std::getenv("MSK_DDS_DOMAIN"); d != nullptr && *d != '\0') {
    uint32_t id = 0;
    const auto [end, ec] = std::from_chars(d, d + std::char_traits<char>::length(d), id);
    if (ec != std::errc() || *end != '\0' || id > 232)
      throw ConfigError(std::string("MSK_DDS_DOMAIN: '") + d + "' is not a domain id 0..232");
    defaults.domain = id;
  }
  if (const char* p = std::getenv("MSK_DDS_PARTITION"); p != nullptr && *p != '\0') defaults.partition = p;
  if (const char* m = std::getenv("MSK_STREAM_MODE"); m != nullptr && *m != '\0') {
    try {
      defaults.streams.mode = parse_stream_mode(m);
    } catch (const ConfigError& e) {
      throw ConfigError(std::string("MSK_STREAM_MODE: ") + e.what());
    }
  }
  if (const char* o = std::getenv("MSK_STREAM_OWNERSHIP"); o != nullptr && *o != '\0') {
    try {
      defaults.streams.ownership = parse_ownership(o);
    } catch (const ConfigError& e) {
      throw ConfigError(std::string("MSK_STREAM_OWNERSHIP: ") + e.what());
    }
  }
  if (const char* s = std::getenv("MSK_OWNERSHIP_STRENGTH"); s != nullptr && *s != '\0')
    defaults.streams.ownership_strength = static_cast<int32_t>(env_number("MSK_OWNERSHIP_STRENGTH", s, 1'000'000));
  if (const char* l = std::getenv("MSK_STREAM_LEASE_MS"); l != nullptr && *l != '\0')
    defaults.streams.lease = std::chrono::milliseconds(env_number("MSK_STREAM_LEASE_MS", l, 3'600'000));
  if (const char* d = std::getenv("MSK_DDS_SECURITY"); d != nullptr && *d != '\0')
    defaults.security = msk::security::files_in(d);
  return defaults;
}

std::chrono::milliseconds participant_lease(const ParticipantOptions& options) noexcept {
  const auto s = options.streams.lease;
  return s.count() > 0 && s < options.lease ? s : options.lease;
}

const char* to_string(StreamMode mode) noexcept { return mode == StreamMode::live ? "live" : "lossless"; }

StreamMode parse_stream_mode(std::string_view name) {
  if (name == "live") return StreamMode::live;
  if (name == "lossless") return StreamMode::lossless;
  throw ConfigError("unknown stream mode '" + std::string(name) + "' (live or lossless)");
}

const char* to_string(Ownership ownership) noexcept { return ownership == Ownership::shared ? "shared" : "exclusive"; }

Ownership parse_ownership(std::string_view name) {
  if (name == "shared") return Ownership::shared;
  if (name == "exclusive") return Ownership::exclusive;
  throw ConfigError("unknown ownership '" + std::string(name) + "' (shared or exclusive)");
}

QosSettings Participant::endpoint_qos(QosSettings qos, bool writer) const noexcept {
  if (!qos.frame_stream) return qos;
  const auto& s = options_.streams;
  if (s.mode == StreamMode::lossless) qos.history_depth = 0;
  qos.ownership = s.ownership;
  if (writer && qos.ownership_strength == 0) qos.ownership_strength = s.ownership_strength;
  if (writer && qos.liveliness_lease.count() == 0) qos.liveliness_lease = s.lease;
  return qos;
}

Participant::Participant(ParticipantOptions options) : options_(std::move(options)) {
  if (options_.domain > 232) throw ConfigError("domain id " + std::to_string(options_.domain) + " is out of 0..232");
  if (!vendor_available(options_.vendor))
    throw ConfigError("DDS vendor '" + std::string(to_string(options_.vendor)) + "' is not built into this binary");
  if (options_.config_file.empty()) options_.config_file = config_from_environment(options_.vendor);
  if (!options_.config_file.empty()) detail::require_readable_file(options_.config_file, "DDS config file");
  // A vendor given a bad identity makes a participant that silently matches nobody; the
  // files are checked here so the fault is an error at start, naming the file.
  if (options_.security.enabled()) {
    try {
      msk::security::check_security_files(options_.security);
    } catch (const msk::security::SecurityError& e) {
      throw ConfigError(std::string("DDS Security: ") + e.what());
    }
  }
#ifdef MSK_BUS_WITH_CYCLONE
  if (options_.vendor == Vendor::cyclone) backend_ = detail::make_cyclone_participant(options_);
#endif
#ifdef MSK_BUS_WITH_FASTDDS
  if (options_.vendor == Vendor::fastdds) backend_ = detail::make_fastdds_participant(options_);
#endif
}

std::vector<std::string> Participant::wait_for_topic(const std::string& topic,
                                                     std::chrono::milliseconds timeout) const {
  std::vector<std::string> types;
  auto found = [&] {
    types.clear();
    for (const auto& t : discovered_topics())
      if (t.topic == topic) types.push_back(t.type_name);
    return types.empty() ? size_t{0} : size_t{1};
  };
  detail::wait_for_count(*backend_->discovery_signal(), found, 1, timeout);
  return types;
}

}  // namespace bus
