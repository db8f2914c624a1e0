// Writes the seed corpus of fuzz_mcap (tests/unit/mcap/corpus, fuzz/seeds/fuzz_mcap), which
// corpus_test.cpp also reads: two small closed files (zstd, lz4) and one recording cut after
// its second chunk, as a crash leaves it. Deterministic: rerun after a format change.
// usage: mcap_make_corpus DIR
#include <mcap/reader.hpp>
#include <mcap/writer.hpp>

#include "mcap_test_support.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  try {
    const std::filesystem::path dir = argv[1];
    const auto write = [&](const char* name, mcap::Compression c) {
      mcap::Writer w = mcap_test::write_samples(dir / name, {.compression = c, .chunk_size = 256},
                                                mcap_test::make_samples(12, 2, 1, 24), 2, false);
      w.write_metadata({"session", {{"subject", "P001"}}});
      w.close();
    };
    write("zstd-closed.bin", mcap::Compression::zstd);
    write("lz4-closed.bin", mcap::Compression::lz4);
    write("none-unclosed.bin", mcap::Compression::none);
    // Cut the last one after its second chunk and that chunk's message indexes.
    const auto cut = dir / "none-unclosed.bin";
    const mcap::ChunkIndex c = mcap::Reader(cut).summary().chunk_indexes.at(1);
    std::filesystem::resize_file(cut, c.chunk_start_offset + c.chunk_length + c.message_index_length);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcap_make_corpus: %s\n", e.what());
    return 1;
  }
}
