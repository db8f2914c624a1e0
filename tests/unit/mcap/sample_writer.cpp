// Writes a sample recording for the external validator (tests/tools/mcap-validate) and
// prints what the validator must find, as the JSON it prints:
//   {"messages":N,"per_topic":{"<topic>":N,...},"chunks":N}
// usage: mcap_sample_writer OUT.mcap none|lz4|zstd
#include <mcap/reader.hpp>
#include <mcap/writer.hpp>

#include "mcap_test_support.hpp"

#include <cstdio>
#include <exception>
#include <map>
#include <string>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s OUT.mcap none|lz4|zstd\n", argv[0]);
    return 2;
  }
  try {
    const std::string name = argv[2] == std::string("none") ? "" : argv[2];
    const mcap::Compression c = mcap::compression_from_name(name);
    const auto samples = mcap_test::make_samples(3000, 3, 2024, 400);
    mcap::Writer w = mcap_test::write_samples(argv[1], {.compression = c, .chunk_size = 16 << 10}, samples, 3, false);
    w.write_metadata({"session", {{"subject", "P001"}, {"trial", "walk"}}});
    w.close();
    const mcap::Reader reader(argv[1]);
    std::map<std::string, uint64_t> per_topic;
    for (const auto& s : samples) ++per_topic[s.topic];
    std::string json = "{\"messages\":" + std::to_string(samples.size()) + ",\"per_topic\":{";
    for (const auto& [topic, n] : per_topic) {
      json += (json.back() == '{' ? "\"" : ",\"") + topic + "\":" + std::to_string(n);
    }
    json += "},\"chunks\":" + std::to_string(reader.summary().chunk_indexes.size()) + "}";
    std::printf("%s\n", json.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcap_sample_writer: %s\n", e.what());
    return 1;
  }
}
