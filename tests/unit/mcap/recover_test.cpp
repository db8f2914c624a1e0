// recover(): a recording whose process died before close() (a forked child that _exits) is
// rebuilt in place with the same schema and channel ids; non-MCAP input is refused.
#include <mcap/recover.hpp>

#include <gtest/gtest.h>

#include "mcap_test_support.hpp"
#include "support/temp_dir.hpp"

#include <sys/wait.h>
#include <unistd.h>

namespace {

using mcap_test::Sample;

// Writes `samples` in a child that exits without closing the writer (as a crash would).
void write_and_die(const std::filesystem::path& file, const std::vector<Sample>& samples, mcap::Compression c) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    auto* w =
        new mcap::Writer(mcap_test::write_samples(file, {.compression = c, .chunk_size = 700}, samples, 5, false));
    (void)w;  // never closed, never destroyed
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

TEST(mcap_recover, UnclosedRecordingInPlace) {
  msk::test_data::TempDir dir("msk-mcap-");
  const auto file = dir / "crashed.mcap";
  const std::vector<Sample> samples = mcap_test::make_samples(300, 5, 21);
  write_and_die(file, samples, mcap::Compression::zstd);

  EXPECT_THROW(mcap::Reader{file}, mcap::FormatError);
  mcap::ScanReport report;
  const std::vector<Sample> found = mcap_test::scan_all(file, &report);
  ASSERT_TRUE(report.stopped);
  EXPECT_NE(report.stopped->find("without a footer"), std::string::npos) << *report.stopped;
  EXPECT_FALSE(report.has_footer);
  EXPECT_EQ(report.valid_end, std::filesystem::file_size(file));
  EXPECT_GT(found.size(), 250u);  // all but the open chunk
  EXPECT_LT(found.size(), samples.size());
  EXPECT_TRUE(std::equal(found.begin(), found.end(), samples.begin()));
  EXPECT_EQ(report.channels.size(), 5u);  // including a channel with no message yet, if any

  const mcap::RecoverReport r = mcap::recover(file, file, {.compression = mcap::Compression::lz4});
  EXPECT_EQ(r.messages_written, found.size());
  EXPECT_EQ(r.scan.messages, found.size());
  EXPECT_EQ(mcap_test::read_all(file), found);
  const mcap::Reader reader(file);
  for (const auto& [id, c] : reader.summary().channels) {
    EXPECT_EQ(c.topic, mcap_test::topic_of(id));
    EXPECT_EQ(c.schema_id, 1 + id % 2);
    EXPECT_EQ(c.metadata.at("index"), std::to_string(id));
  }
  EXPECT_EQ(reader.summary().schemas.at(2).name, "msk::B");
  EXPECT_EQ(reader.summary().chunk_indexes.at(0).compression, "lz4");
  // Only the recovered file is left in the folder (no temporary).
  size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(file.parent_path())) ++entries;
  EXPECT_EQ(entries, 1u);
}

TEST(mcap_recover, ClosedFileIsCopiedWhole) {
  msk::test_data::TempDir dir("msk-mcap-");
  const std::vector<Sample> samples = mcap_test::make_samples(120, 3, 4);
  mcap_test::write_samples(dir / "a.mcap", {.chunk_size = 512}, samples, 3);
  const mcap::RecoverReport r = mcap::recover(dir / "a.mcap", dir / "b.mcap");
  EXPECT_TRUE(r.scan.has_footer);
  EXPECT_FALSE(r.scan.stopped);
  EXPECT_EQ(mcap_test::read_all(dir / "b.mcap"), samples);
}

TEST(mcap_recover, RefusesWhatIsNotMcap) {
  msk::test_data::TempDir dir("msk-mcap-");
  const std::string text = "not an mcap file at all";
  mcap_test::write_bytes(dir / "x.txt", text.data(), text.size());
  EXPECT_THROW(mcap::recover(dir / "x.txt", dir / "y.mcap"), mcap::FormatError);
  EXPECT_FALSE(std::filesystem::exists(dir / "y.mcap"));
  EXPECT_THROW(mcap::recover(dir / "missing.mcap", dir / "y.mcap"), mcap::IoError);
}

}  // namespace
