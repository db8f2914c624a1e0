// Disk full, simulated with the file size limit (RLIMIT_FSIZE, EFBIG) in forked children:
// the writer throws DiskFullError and leaves a file that Reader opens or recover rebuilds,
// holding every message of every chunk written before the error.
#include <mcap/recover.hpp>

#include <gtest/gtest.h>

#include "mcap_test_support.hpp"
#include "support/temp_dir.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <optional>

namespace {

using mcap_test::Sample;

// What the child reports through a pipe.
struct Outcome {
  int kind = 0;            // 1: DiskFullError, 2: never full, 3: another exception
  uint64_t committed = 0;  // statistics().message_count after the error
  char what[400] = {};
};

Outcome write_until_full(const std::filesystem::path& file, rlim_t limit, const std::vector<Sample>& samples) {
  int fds[2];
  EXPECT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    Outcome out;
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit rl{limit, limit};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    std::optional<mcap::Writer> w;
    try {
      w.emplace(file, mcap::WriterOptions{.compression = mcap::Compression::none, .chunk_size = 2048});
      const std::string idl = "module msk { struct A { long x; }; };";
      w->add_schema("msk::A", "omgidl", std::as_bytes(std::span(idl)));
      for (int c = 0; c < 2; ++c) w->add_channel(1, mcap_test::topic_of(c), "cdr");
      for (const Sample& s : samples) w->write({s.channel_id, s.sequence, s.log_time, s.publish_time, s.data});
      w->close();
      out.kind = 2;
    } catch (const mcap::DiskFullError& e) {
      out.kind = 1;
      out.committed = w ? w->statistics().message_count : 0;
      std::strncpy(out.what, e.what(), sizeof out.what - 1);
      if (w && w->is_open()) out.kind = 3;
    } catch (const std::exception& e) {
      out.kind = 3;
      std::strncpy(out.what, e.what(), sizeof out.what - 1);
    }
    (void)!::write(fds[1], &out, sizeof out);
    ::_exit(0);
  }
  ::close(fds[1]);
  Outcome out;
  EXPECT_EQ(::read(fds[0], &out, sizeof out), static_cast<ssize_t>(sizeof out));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  return out;
}

TEST(mcap_disk_full, FileSizeLimitLeavesEveryCompleteChunk) {
  msk::test_data::TempDir dir("msk-mcap-");
  std::vector<Sample> samples = mcap_test::make_samples(400, 2, 3, 150);
  const auto file = dir / "full.mcap";
  const auto fixed = dir / "fixed.mcap";
  int indexed = 0, footer_only = 0, bare = 0;
  std::vector<rlim_t> limits = {1, 20, 40, 100};
  for (rlim_t l = 150; l < 14000; l += 23) limits.push_back(l);
  for (const rlim_t limit : limits) {
    SCOPED_TRACE("limit " + std::to_string(limit));
    const Outcome out = write_until_full(file, limit, samples);
    ASSERT_EQ(out.kind, 1) << out.what;
    EXPECT_NE(std::string(out.what).find(file.string()), std::string::npos) << out.what;
    EXPECT_NE(std::string(out.what).find("disk full"), std::string::npos) << out.what;
    ASSERT_LE(std::filesystem::file_size(file), limit);
    const std::vector<Sample> expected(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(out.committed));

    mcap::ScanReport report;
    ASSERT_EQ(mcap_test::scan_all(file, &report), expected);
    try {
      ASSERT_EQ(mcap_test::read_all(file), expected);
      ++indexed;
    } catch (const mcap::FormatError&) {
      report.has_footer ? ++footer_only : ++bare;
    }
    ASSERT_NO_THROW(mcap::recover(file, fixed));
    ASSERT_EQ(mcap_test::read_all(fixed), expected);
  }
  // The sweep reaches all three endings: summary written, bare footer, no room for a footer.
  EXPECT_GT(indexed, 0);
  EXPECT_GT(footer_only, 0);
  EXPECT_GT(bare, 0);
  RecordProperty("indexed", indexed);
  RecordProperty("footer_only", footer_only);
  RecordProperty("bare", bare);
}

}  // namespace
