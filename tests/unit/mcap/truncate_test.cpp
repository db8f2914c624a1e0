// A 3-chunk file cut at every byte offset: scan never throws and delivers exactly the
// messages of the chunks that are whole; recover turns every prefix into a file Reader opens.
#include <mcap/recover.hpp>

#include <gtest/gtest.h>

#include "mcap_test_support.hpp"
#include "support/temp_dir.hpp"

namespace {

using mcap::Compression;
using mcap_test::Sample;

class mcap_truncate : public ::testing::TestWithParam<Compression> {};

TEST_P(mcap_truncate, EveryByteOffset) {
  msk::test_data::TempDir dir("msk-mcap-");
  const auto full = dir / "full.mcap";
  // Three chunks of 4, 6 and 5 messages (flushed by hand), and metadata between them.
  const std::vector<Sample> samples = mcap_test::make_samples(15, 3, 7, 40);
  const size_t group_end[3] = {4, 10, 15};
  {
    mcap::Writer w = mcap_test::write_samples(full, {.compression = GetParam(), .chunk_size = 1 << 20}, {}, 3, false);
    size_t i = 0;
    for (size_t g = 0; g < 3; ++g) {
      for (; i < group_end[g]; ++i) {
        const Sample& s = samples[i];
        w.write({s.channel_id, s.sequence, s.log_time, s.publish_time, s.data});
      }
      w.flush();
      if (g == 0) w.write_metadata({"session", {{"k", "v"}}});
    }
  }
  const mcap::Reader reader(full);
  const auto& chunks = reader.summary().chunk_indexes;
  ASSERT_EQ(chunks.size(), 3u);
  const std::vector<char> bytes = mcap_test::read_bytes(full);

  const auto cut = dir / "cut.mcap";
  const auto fixed = dir / "fixed.mcap";
  for (size_t k = 0; k <= bytes.size(); ++k) {
    SCOPED_TRACE("truncated to " + std::to_string(k) + " of " + std::to_string(bytes.size()) + " bytes");
    mcap_test::write_bytes(cut, bytes.data(), k);
    size_t whole = 0;
    while (whole < 3 && chunks[whole].chunk_start_offset + chunks[whole].chunk_length <= k) ++whole;
    const std::vector<Sample> expected(samples.begin(),
                                       samples.begin() + static_cast<std::ptrdiff_t>(whole ? group_end[whole - 1] : 0));
    mcap::ScanReport report;
    std::vector<Sample> got;
    ASSERT_NO_THROW(got = mcap_test::scan_all(cut, &report));
    ASSERT_EQ(got, expected);
    EXPECT_EQ(report.complete_chunks, whole);
    EXPECT_LE(report.valid_end, k);
    EXPECT_EQ(report.has_footer, k == bytes.size());
    EXPECT_EQ(report.stopped.has_value(), k != bytes.size());

    mcap::RecoverReport recovered;
    ASSERT_NO_THROW(recovered = mcap::recover(cut, fixed, {.compression = GetParam()}));
    EXPECT_EQ(recovered.messages_written, expected.size());
    std::vector<Sample> back;
    ASSERT_NO_THROW(back = mcap_test::read_all(fixed));
    ASSERT_EQ(back, expected);
    const mcap::Reader again(fixed);
    EXPECT_EQ(again.summary().channels.size(), report.channels.size());
    EXPECT_EQ(again.summary().metadata.size(), report.metadata.size());
  }
}

INSTANTIATE_TEST_SUITE_P(compressions, mcap_truncate,
                         ::testing::Values(Compression::none, Compression::lz4, Compression::zstd),
                         [](const auto& info) { return mcap_test::name_of(info.param); });

}  // namespace
