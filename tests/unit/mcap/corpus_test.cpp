// The committed seed corpus (written by mcap_make_corpus) still reads: files written by an
// earlier build of the writer stay readable, and the unclosed one recovers.
#include <mcap/recover.hpp>

#include <gtest/gtest.h>

#include "mcap_test_support.hpp"
#include "support/temp_dir.hpp"

namespace {

const std::filesystem::path kCorpus = MSK_TEST_CORPUS_DIR;

TEST(mcap_corpus, ClosedFilesRead) {
  for (const char* name : {"zstd-closed.bin", "lz4-closed.bin"}) {
    SCOPED_TRACE(name);
    const std::vector<mcap_test::Sample> expected = mcap_test::make_samples(12, 2, 1, 24);
    EXPECT_EQ(mcap_test::read_all(kCorpus / name), expected);
    const mcap::Reader reader(kCorpus / name);
    EXPECT_EQ(reader.summary().metadata.at(0).values.at("subject"), "P001");
    EXPECT_GE(reader.summary().chunk_indexes.size(), 2u);
    mcap::ScanReport report;
    EXPECT_EQ(mcap_test::scan_all(kCorpus / name, &report), expected);
    EXPECT_TRUE(report.has_footer);
  }
}

TEST(mcap_corpus, UnclosedFileRecovers) {
  const auto file = kCorpus / "none-unclosed.bin";
  EXPECT_THROW(mcap::Reader{file}, mcap::FormatError);
  mcap::ScanReport report;
  const auto found = mcap_test::scan_all(file, &report);
  EXPECT_EQ(report.complete_chunks, 2u);
  ASSERT_FALSE(found.empty());
  const auto all = mcap_test::make_samples(12, 2, 1, 24);
  EXPECT_TRUE(std::equal(found.begin(), found.end(), all.begin()));
  msk::test_data::TempDir dir("msk-mcap-");
  mcap::recover(file, dir / "fixed.mcap");
  EXPECT_EQ(mcap_test::read_all(dir / "fixed.mcap"), found);
}

}  // namespace
