// mcap::recover: scan a damaged file, rewrite what it holds as a new, indexed file.
#include "file.hpp"
#include "wire.hpp"

#include <mcap/recover.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <system_error>

namespace mcap {
namespace {

// The file starts with the MCAP magic (or, if shorter, with the start of it).
bool starts_like_mcap(const std::filesystem::path& file) {
  const detail::Fd fd = detail::open_read(file);
  std::byte head[detail::kMagic.size()] = {};
  const size_t n = static_cast<size_t>(std::min<uint64_t>(detail::file_size(fd, file), sizeof head));
  return detail::read_at(fd, file, 0, head, n) && std::memcmp(head, detail::kMagic.data(), n) == 0;
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  return a == b || std::filesystem::equivalent(a, b, ec);
}

// A name beside `file` for its replacement: ".<name>.recover-<pid>-<n>".
std::filesystem::path temp_beside(const std::filesystem::path& file) {
  static std::atomic<unsigned> counter{0};
  return file.parent_path() /
         ("." + file.filename().string() + ".recover-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
}

uint64_t rewrite(const std::filesystem::path& in, const ScanReport& found, const std::filesystem::path& out,
                 const WriterOptions& options) {
  Writer writer(out, options);
  // Added in id order, so files whose ids are dense from 1 (schemas) and 0 (channels), as
  // our Writer's are, keep them; others are renumbered consistently.
  std::map<uint16_t, uint16_t> schema_ids;
  std::map<uint16_t, uint16_t> channel_ids;
  for (const auto& [id, s] : found.schemas) schema_ids[id] = writer.add_schema(s.name, s.encoding, s.data);
  for (const auto& [id, c] : found.channels) {
    const uint16_t schema = c.schema_id == 0 ? 0 : schema_ids.at(c.schema_id);
    channel_ids[id] = writer.add_channel(schema, c.topic, c.message_encoding, c.metadata);
  }
  for (const Metadata& m : found.metadata) writer.write_metadata(m);
  uint64_t written = 0;
  scan(in, [&](const Channel& channel, const Message& m) {
    const auto it = channel_ids.find(channel.id);
    if (it == channel_ids.end()) throw IoError(in.string() + ": changed while being recovered");
    writer.write({it->second, m.sequence, m.log_time, m.publish_time, m.data});
    ++written;
  });
  writer.close();
  return written;
}

}  // namespace

RecoverReport recover(const std::filesystem::path& in, const std::filesystem::path& out, const WriterOptions& options) {
  if (!starts_like_mcap(in)) throw FormatError(in.string(), 0, "not an MCAP file (bad magic)");
  RecoverReport report;
  report.scan = scan(in);
  if (!same_file(in, out)) {
    report.messages_written = rewrite(in, report.scan, out, options);
    return report;
  }
  const std::filesystem::path temp = temp_beside(out);
  try {
    report.messages_written = rewrite(in, report.scan, temp, options);
    std::filesystem::rename(temp, out);
  } catch (const std::filesystem::filesystem_error& e) {
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw IoError(out.string() + ": cannot replace with the recovered file: " + e.code().message());
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw;
  }
  return report;
}

}  // namespace mcap
