// msk-bag info, verify, frames, recover and filter: the verbs that work on files alone.
#include "verbs.hpp"

#include <recorder/bag_writer.hpp>
#include <recorder/frames.hpp>
#include <recorder/recording.hpp>
#include <recorder/scene.hpp>

#include <mcap/recover.hpp>

#include <cstdio>
#include <memory>

namespace msk::recorder::cli {
namespace {

struct FileFlags {
  TopicFlags topics;
  std::string input, output, compression = "zstd";
  double start = 0, end = -1;
};

mcap::Compression compression_of(const std::string& name) {
  return mcap::compression_from_name(name == "none" ? "" : name);
}

int run_info(const FileFlags& f) {
  std::fputs(format_summary(summarise_recording(recording_files(f.input))).c_str(), stdout);
  return 0;
}

// Per frame stream topic and instance: frames held, first..last, the missing ranges, and the
// latency from the source stamp to the recorder's receipt.
int run_frames(const FileFlags& f, bool json) {
  using ull = unsigned long long;
  uint64_t missing = 0;
  for (const auto& [key, c] : frame_coverage(recording_files(f.input))) {
    const auto& [topic, instance] = key;
    std::string ranges;
    for (const auto& [a, b] : c.missing)
      ranges +=
          (ranges.empty() ? "" : ",") + (a == b ? std::to_string(a) : std::to_string(a) + "-" + std::to_string(b));
    missing += c.missing_count();
    const auto& l = c.latency;
    if (json)
      std::printf(
          "{\"topic\":\"%s\",\"instance\":\"%s\",\"samples\":%llu,\"frames\":%llu,\"first\":%llu,"
          "\"last\":%llu,\"missing\":%llu,\"missing_ranges\":\"%s\",\"latency_median_ms\":%.3f,"
          "\"latency_p99_ms\":%.3f,\"latency_max_ms\":%.3f}\n",
          topic.c_str(), instance.c_str(), ull(c.samples), ull(c.distinct()), ull(c.first), ull(c.last),
          ull(c.missing_count()), ranges.c_str(), l.median_s * 1e3, l.p99_s * 1e3, l.max_s * 1e3);
    else
      std::printf(
          "  %-16s %-28s frames %llu..%llu: %llu held (%llu samples), %llu missing%s%s; latency median %.1f ms, p99 "
          "%.1f ms\n",
          topic.c_str(), instance.c_str(), ull(c.first), ull(c.last), ull(c.distinct()), ull(c.samples),
          ull(c.missing_count()), ranges.empty() ? "" : ": ", ranges.c_str(), l.median_s * 1e3, l.p99_s * 1e3);
  }
  if (!json) std::printf("msk-bag: %llu frame(s) missing in all\n", ull(missing));
  return 0;
}

int run_recover(const FileFlags& f) {
  const std::string out = f.output.empty() ? f.input : f.output;
  const mcap::RecoverReport r =
      mcap::recover(f.input, out, mcap::WriterOptions{.compression = compression_of(f.compression)});
  std::printf("msk-bag: %s: %llu complete chunks, %llu messages, %zu channels; valid up to byte %llu%s%s\n",
              f.input.c_str(), static_cast<unsigned long long>(r.scan.complete_chunks),
              static_cast<unsigned long long>(r.messages_written), r.scan.channels.size(),
              static_cast<unsigned long long>(r.scan.valid_end), r.scan.stopped ? "; stopped at " : "",
              r.scan.stopped ? r.scan.stopped->c_str() : "");
  std::printf("msk-bag: wrote %s\n", out.c_str());
  return 0;
}

int run_filter(const FileFlags& f) {
  const TopicSelection selection(f.topics.selection);
  BagWriter out(BagOptions{.path = f.output, .compression = compression_of(f.compression)});
  const auto files = recording_files(f.input);
  const RecordingExtent extent = describe_recording(files);
  const int64_t from = extent.start_ns + static_cast<int64_t>(f.start * 1e9);
  const int64_t to = f.end >= 0 ? extent.start_ns + static_cast<int64_t>(f.end * 1e9) : extent.end_ns;
  std::vector<int64_t> stream_in_out;
  uint64_t kept = 0;
  read_recording(files, [&](const PlaybackSample& s) {
    if (s.stream_id >= stream_in_out.size()) stream_in_out.resize(s.stream_id + 1, -2);
    int64_t& id = stream_in_out[s.stream_id];
    if (id == -2) id = selection.matches(s.stream->topic) ? static_cast<int64_t>(out.add_stream(*s.stream)) : -1;
    const auto t = static_cast<int64_t>(s.message->log_time);
    if (id < 0 || t < from || t > to) return true;
    out.write(RecordedSample{.stream = static_cast<uint32_t>(id),
                             .receive_ns = t,
                             .source_ns = static_cast<int64_t>(s.message->publish_time),
                             .sequence = s.message->sequence,
                             .cdr = s.message->data});
    ++kept;
    return true;
  });
  out.close();
  std::printf("msk-bag: kept %llu of %llu messages in %s\n", static_cast<unsigned long long>(kept),
              static_cast<unsigned long long>(extent.messages), f.output.c_str());
  return 0;
}

// The recording with Foxglove's scene beside it: every message copied, scene channels a
// previous export wrote left out (they are made anew).
int run_export_scene(const FileFlags& f) {
  BagWriter out(BagOptions{.path = f.output, .compression = compression_of(f.compression), .foxglove_scene = true});
  std::vector<int64_t> stream_in_out;
  read_recording(recording_files(f.input), [&](const PlaybackSample& s) {
    if (s.stream_id >= stream_in_out.size()) stream_in_out.resize(s.stream_id + 1, -2);
    int64_t& id = stream_in_out[s.stream_id];
    if (id == -2) id = scene_schema(s.stream->type_name) ? -1 : static_cast<int64_t>(out.add_stream(*s.stream));
    if (id < 0) return true;
    out.write(RecordedSample{.stream = static_cast<uint32_t>(id),
                             .receive_ns = static_cast<int64_t>(s.message->log_time),
                             .source_ns = static_cast<int64_t>(s.message->publish_time),
                             .sequence = s.message->sequence,
                             .cdr = s.message->data});
    return true;
  });
  out.close();
  std::printf("msk-bag: %llu messages and %llu scene messages in %s\n", static_cast<unsigned long long>(out.messages()),
              static_cast<unsigned long long>(out.scene_messages()), f.output.c_str());
  if (out.scene_failures() > 0)
    std::fprintf(stderr, "msk-bag: %llu samples without a scene; the first: %s\n",
                 static_cast<unsigned long long>(out.scene_failures()), out.first_scene_error().c_str());
  return out.scene_failures() > 0 ? 1 : 0;
}

/// Per stream: samples, and the gaps in its DDS sequence numbers (streams a Fast DDS
/// recorder took carry them; Cyclone does not tell them, so its streams are only counted).
int run_verify(const FileFlags& f) {
  struct Seen {
    uint64_t messages = 0, gaps = 0, missing = 0;
    uint32_t last = 0;
  };
  std::map<uint32_t, Seen> seen;
  const RecordingIndex index = read_recording(recording_files(f.input), [&](const PlaybackSample& s) {
    Seen& x = seen[s.stream_id];
    const uint32_t seq = s.message->sequence;
    if (x.messages > 0 && seq != x.last + 1) {
      ++x.gaps;
      if (seq > x.last) x.missing += seq - x.last - 1;
    }
    x.last = seq;
    ++x.messages;
    return true;
  });
  uint64_t gaps = 0, checked = 0;
  for (const auto& [id, x] : seen) {
    const StreamInfo& s = index.streams[id];
    std::printf(
        "  %-24s %s %8llu samples, %s\n", s.topic.c_str(), s.writer.to_string().c_str(),
        static_cast<unsigned long long>(x.messages),
        !s.dds_sequence ? "no DDS sequence numbers (counted only)"
        : x.gaps == 0
            ? "sequence numbers contiguous"
            : ("GAPS: " + std::to_string(x.gaps) + " gaps, " + std::to_string(x.missing) + " samples missing").c_str());
    if (s.dds_sequence) {
      ++checked;
      gaps += x.gaps;
    }
  }
  std::printf("msk-bag: %zu streams, %llu with DDS sequence numbers, %llu gaps\n", seen.size(),
              static_cast<unsigned long long>(checked), static_cast<unsigned long long>(gaps));
  return gaps == 0 ? 0 : 1;
}

CLI::App* with_compression(CLI::App* sub, FileFlags& f) {
  sub->add_option("--compression", f.compression, "chunk compression of the file written: none, lz4 or zstd")
      ->check(CLI::IsMember({"none", "lz4", "zstd"}));
  return sub;
}

}  // namespace

Verb add_export_scene(CLI::App& app) {
  auto flags = std::make_shared<FileFlags>();
  CLI::App* sub =
      with_compression(app.add_subcommand("export-scene",
                                          "copy a recording and add Foxglove's 3D scene made from it (foxglove/scene, "
                                          "foxglove/transforms, foxglove/series)"),
                       *flags);
  sub->add_option("input", flags->input, "the recording's (first) file")->required();
  sub->add_option("output", flags->output, "the new file")->required();
  return {sub, [flags] { return run_export_scene(*flags); }};
}

Verb add_info(CLI::App& app) {
  auto flags = std::make_shared<FileFlags>();
  CLI::App* sub = app.add_subcommand("info", "topics, types, message counts, rates and duration of a recording");
  sub->add_option("input", flags->input, "the recording's (first) file")->required();
  return {sub, [flags] { return run_info(*flags); }};
}

Verb add_verify(CLI::App& app) {
  auto flags = std::make_shared<FileFlags>();
  CLI::App* sub = app.add_subcommand("verify", "check that no sample is missing: DDS sequence numbers per writer");
  sub->add_option("input", flags->input, "the recording's (first) file")->required();
  return {sub, [flags] { return run_verify(*flags); }};
}

Verb add_frames(CLI::App& app) {
  auto flags = std::make_shared<FileFlags>();
  auto json = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "frames",
      "which frame indices each frame stream topic and instance holds, the missing ranges, and the latency from "
      "the source stamp to the recorder's receipt");
  sub->add_option("input", flags->input, "the recording's (first) file")->required();
  sub->add_flag("--json", *json, "one JSON object per topic and instance");
  return {sub, [flags, json] { return run_frames(*flags, *json); }};
}

Verb add_recover(CLI::App& app) {
  auto flags = std::make_shared<FileFlags>();
  CLI::App* sub = with_compression(
      app.add_subcommand("recover", "rebuild the index and summary of a file that was not closed (e.g. after a crash)"),
      *flags);
  sub->add_option("input", flags->input, "the damaged file")->required();
  sub->add_option("-o,--output", flags->output, "where to write the rebuilt file (default: replace the input)");
  return {sub, [flags] { return run_recover(*flags); }};
}

Verb add_filter(CLI::App& app) {
  auto flags = std::make_shared<FileFlags>();
  CLI::App* sub =
      with_compression(app.add_subcommand("filter", "copy some topics / a time window to a new file"), *flags);
  flags->topics.add_to(*sub);
  sub->add_option("input", flags->input, "the recording's (first) file")->required();
  sub->add_option("-o,--output", flags->output, "the new file")->required();
  sub->add_option("--start", flags->start, "skip the first S seconds")->check(CLI::NonNegativeNumber);
  sub->add_option("--end", flags->end, "stop S seconds after the recording's start");
  return {sub, [flags] { return run_filter(*flags); }};
}

}  // namespace msk::recorder::cli
