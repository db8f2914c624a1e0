// Hostile input: seeded random corruption of small files and hand-made impossible sizes.
// scan never throws for content; Reader throws nothing but FormatError; neither crashes,
// hangs or allocates beyond its caps.
#include <mcap/reader.hpp>

#include <gtest/gtest.h>

#include "mcap_test_support.hpp"
#include "support/temp_dir.hpp"

#include <cstring>

namespace {

using mcap::Compression;

// Runs scan and Reader (with for_each_message) on `file`; only FormatError may escape Reader.
void read_hostile(const std::filesystem::path& file) {
  mcap::ScanReport report;
  EXPECT_NO_THROW(report = mcap::scan(file, [](const mcap::Channel&, const mcap::Message&) {}));
  EXPECT_LE(report.valid_end, std::filesystem::file_size(file));
  try {
    const mcap::Reader reader(file);
    reader.for_each_message([](const mcap::Channel&, const mcap::Message&) {});
  } catch (const mcap::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("byte "), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a FormatError: " << e.what();
  }
}

std::vector<char> sample_file(const msk::test_data::TempDir& dir, Compression c) {
  const auto file = dir / "base.mcap";
  mcap::Writer w = mcap_test::write_samples(file, {.compression = c, .chunk_size = 300},
                                            mcap_test::make_samples(25, 3, 99, 60), 3, false);
  w.write_metadata({"session", {{"a", "b"}}});
  w.close();
  return mcap_test::read_bytes(file);
}

TEST(mcap_corrupt, SeededRandomDamage) {
  msk::test_data::TempDir dir("msk-mcap-");
  const std::vector<char> bases[3] = {sample_file(dir, Compression::none), sample_file(dir, Compression::lz4),
                                      sample_file(dir, Compression::zstd)};
  const auto file = dir / "bad.mcap";
  for (uint32_t seed = 0; seed < 2000; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    std::vector<char> bytes = bases[seed % 3];
    const int kind = static_cast<int>(rng() % 4);
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t at = rng() % bytes.size();
      if (kind == 0) {
        bytes[at] = static_cast<char>(bytes[at] ^ (1 << (rng() % 8)));  // one bit
      } else if (kind == 1) {
        bytes[at] = static_cast<char>(rng());  // one byte
      } else if (kind == 2) {
        // A large little-endian value over 8 bytes (lengths, sizes, offsets).
        const uint64_t v = rng() % 2 ? UINT64_MAX - rng() % 16 : (uint64_t{rng()} << (rng() % 40));
        for (size_t i = 0; i < 8 && at + i < bytes.size(); ++i) bytes[at + i] = static_cast<char>(v >> (8 * i));
      } else {
        bytes.resize(std::max<size_t>(1, at));  // cut, then damage again
      }
    }
    mcap_test::write_bytes(file, bytes.data(), bytes.size());
    read_hostile(file);
  }
}

// Offsets of the fields of the first chunk record of a file written by write_samples.
struct FirstChunk {
  size_t record = 0;  // the opcode
  size_t uncompressed_size() const { return record + 9 + 16; }
};

FirstChunk first_chunk(const std::filesystem::path& file) {
  return {static_cast<size_t>(mcap::Reader(file).summary().chunk_indexes.at(0).chunk_start_offset)};
}

void put_u64(std::vector<char>& bytes, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) bytes[at + i] = static_cast<char>(v >> (8 * i));
}

TEST(mcap_corrupt, ImpossibleSizesAreRefusedWithoutAllocating) {
  msk::test_data::TempDir dir("msk-mcap-");
  for (Compression c : {Compression::none, Compression::lz4, Compression::zstd}) {
    const std::vector<char> base = sample_file(dir, c);
    const FirstChunk chunk = first_chunk(dir / "base.mcap");
    const auto file = dir / "huge.mcap";
    for (uint64_t claim : {uint64_t{1} << 30, (uint64_t{1} << 30) + 1, uint64_t{1} << 40, UINT64_MAX}) {
      std::vector<char> bytes = base;
      put_u64(bytes, chunk.uncompressed_size(), claim);
      mcap_test::write_bytes(file, bytes.data(), bytes.size());
      mcap::ScanReport report;
      ASSERT_NO_THROW(report = mcap::scan(file));
      ASSERT_TRUE(report.stopped);
      EXPECT_NE(report.stopped->find("byte " + std::to_string(chunk.record)), std::string::npos) << *report.stopped;
      EXPECT_EQ(report.complete_chunks, 0u);
      EXPECT_THROW(mcap::Reader(file).for_each_message({}), mcap::FormatError);
    }
    // A record length past the end of the file.
    std::vector<char> bytes = base;
    put_u64(bytes, chunk.record + 1, UINT64_MAX);
    mcap_test::write_bytes(file, bytes.data(), bytes.size());
    const mcap::ScanReport report = mcap::scan(file);
    ASSERT_TRUE(report.stopped);
    EXPECT_NE(report.stopped->find("runs past the end of the file"), std::string::npos) << *report.stopped;
    EXPECT_EQ(report.valid_end, chunk.record);
  }
}

TEST(mcap_corrupt, NotMcapAndEmptyFiles) {
  msk::test_data::TempDir dir("msk-mcap-");
  const auto file = dir / "x.mcap";
  for (const std::string& content : {std::string(), std::string("\x89MCA"), std::string("hello world, not mcap"),
                                     std::string("\x89MCAP0\r\n"), std::string("\x89MCAP0\r\n\x02")}) {
    mcap_test::write_bytes(file, content.data(), content.size());
    const mcap::ScanReport report = mcap::scan(file);
    EXPECT_TRUE(report.stopped);
    EXPECT_EQ(report.messages, 0u);
    EXPECT_THROW(mcap::Reader{file}, mcap::FormatError);
  }
}

TEST(mcap_corrupt, SummaryCrcIsChecked) {
  msk::test_data::TempDir dir("msk-mcap-");
  std::vector<char> bytes = sample_file(dir, Compression::zstd);
  const auto file = dir / "crc.mcap";
  bytes[bytes.size() - 8 - 29 - 2] ^= 1;  // inside the last summary offset record
  mcap_test::write_bytes(file, bytes.data(), bytes.size());
  try {
    mcap::Reader{file};
    ADD_FAILURE() << "summary CRC not checked";
  } catch (const mcap::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("summary CRC mismatch"), std::string::npos) << e.what();
  }
  EXPECT_EQ(mcap::scan(file).messages, 25u);  // the data section is intact
}

}  // namespace
