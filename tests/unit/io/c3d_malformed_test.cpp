// C3D reader on hostile input: corrupted synthetic files (wrong key, processor, offsets,
// counts, rates, scales, units, truncation, random byte flips) must give a ParseError naming
// the file and the byte offset, never a crash or another exception.
#include <io/c3d.hpp>

#include "c3d_test_writer.hpp"
#include "motion_test_support.hpp"

#include <cmath>
#include <functional>
#include <random>

namespace msk::io {
namespace {

using test::BuiltC3d;
using test::SynthC3d;

BuiltC3d base() {
  SynthC3d s;
  s.labels = {"A", "B"};
  s.frames = 4;
  for (int i = 0; i < 8; ++i) s.points.push_back({1.0 + i, 2.0, 3.0, 0.0});
  return test::build_c3d(s);
}

const char* const kName = "corrupt.c3d";

C3dReadResult parse(const std::vector<uint8_t>& b) { return parse_c3d(std::span(b.data(), b.size()), kName); }

void put16(std::vector<uint8_t>& b, size_t at, uint16_t v) { test::c3d_writer_detail::put16(b, at, v, 84); }
void put_float(std::vector<uint8_t>& b, size_t at, float v) { test::c3d_writer_detail::put_float(b, at, v, 84); }

struct Corruption {
  const char* name;
  std::function<void(BuiltC3d&)> apply;
  std::function<uint64_t(const BuiltC3d&)> offset;  // expected byte offset
  const char* reason;
};

std::vector<Corruption> corruptions() {
  auto at = [](uint64_t v) { return [v](const BuiltC3d&) { return v; }; };
  auto record = [](const char* key, uint64_t plus) {
    return [key, plus](const BuiltC3d& b) { return b.record.at(key) + plus; };
  };
  return {
      {"WrongKeyByte", [](BuiltC3d& b) { b.bytes[1] = 0x51; }, at(1), "key byte"},
      {"ParameterBlockZero", [](BuiltC3d& b) { b.bytes[0] = 0; }, at(0), "parameter section pointer"},
      {"ParameterBlockPastEnd", [](BuiltC3d& b) { b.bytes[0] = 200; }, at(0), "past the end of the file"},
      {"UnknownProcessor", [](BuiltC3d& b) { b.bytes[515] = 83; }, at(515), "processor"},
      {"ParameterBlocksPastEnd", [](BuiltC3d& b) { b.bytes[514] = 255; }, at(514), "runs past the end"},
      {"NextOffsetPastSection", [](BuiltC3d& b) { put16(b.bytes, b.record.at("POINT:USED") + 6, 0x7FFF); },
       record("POINT:USED", 6), "past the parameter section"},
      {"NegativeNextOffset", [](BuiltC3d& b) { put16(b.bytes, b.record.at("POINT:USED") + 6, 0xFFF0); },
       record("POINT:USED", 6), "negative"},
      {"UnknownElementType", [](BuiltC3d& b) { b.bytes[b.record.at("POINT:RATE") + 8] = 3; }, record("POINT:RATE", 8),
       "element length 3"},
      {"TooManyDimensions", [](BuiltC3d& b) { b.bytes[b.record.at("POINT:RATE") + 9] = 8; }, record("POINT:RATE", 9),
       "dimensions"},
      {"DimensionsOverrunRecord", [](BuiltC3d& b) { b.bytes[b.record.at("POINT:LABELS") + 13] = 200; },
       record("POINT:LABELS", 0), "runs past its record"},
      {"HugeFrameCount", [](BuiltC3d& b) { put16(b.bytes, b.data.at("POINT:FRAMES"), 30000); },
       [](const BuiltC3d& b) { return b.data_start; }, "data section truncated"},
      {"HugePointCount", [](BuiltC3d& b) { put16(b.bytes, b.data.at("POINT:USED"), 65535); },
       [](const BuiltC3d& b) { return b.data_start; }, "data section truncated"},
      {"HugeAnalogCount", [](BuiltC3d& b) { put16(b.bytes, b.data.at("ANALOG:USED"), 32767); },
       [](const BuiltC3d& b) { return b.data_start; }, "data section truncated"},
      {"AnalogRateNotMultiple", [](BuiltC3d& b) { put_float(b.bytes, b.data.at("ANALOG:RATE"), 250.0F); },
       record("ANALOG:RATE", 0), "whole multiple"},
      {"NaNScale", [](BuiltC3d& b) { put_float(b.bytes, b.data.at("POINT:SCALE"), std::nanf("")); },
       record("POINT:SCALE", 0), "POINT:SCALE"},
      {"ZeroScale", [](BuiltC3d& b) { put_float(b.bytes, b.data.at("POINT:SCALE"), 0.0F); }, record("POINT:SCALE", 0),
       "POINT:SCALE"},
      {"ZeroRate", [](BuiltC3d& b) { put_float(b.bytes, b.data.at("POINT:RATE"), 0.0F); }, record("POINT:RATE", 0),
       "POINT:RATE"},
      {"NaNRate", [](BuiltC3d& b) { put_float(b.bytes, b.data.at("POINT:RATE"), std::nanf("")); },
       record("POINT:RATE", 0), "POINT:RATE"},
      {"UnknownUnits", [](BuiltC3d& b) { b.bytes[b.data.at("POINT:UNITS")] = 'x'; }, record("POINT:UNITS", 0),
       "POINT:UNITS"},
      {"DataStartInHeader", [](BuiltC3d& b) { put16(b.bytes, b.data.at("POINT:DATA_START"), 1); }, at(16),
       "not after the parameter section"},
      {"DataStartPastEnd", [](BuiltC3d& b) { put16(b.bytes, b.data.at("POINT:DATA_START"), 60000); }, at(16),
       "past the end of the file"},
  };
}

class c3d_corrupt : public ::testing::TestWithParam<size_t> {};

TEST_P(c3d_corrupt, ThrowsParseErrorAtOffset) {
  const Corruption c = corruptions()[GetParam()];
  BuiltC3d b = base();
  c.apply(b);
  const std::string msg = test::expect_parse_error([&] { parse(b.bytes); }, kName, Position::byte_offset, c.offset(b));
  EXPECT_NE(msg.find(c.reason), std::string::npos) << c.name << ": " << msg;
}

INSTANTIATE_TEST_SUITE_P(Cases, c3d_corrupt, ::testing::Range<size_t>(0, corruptions().size()),
                         [](const auto& info) { return std::string(corruptions()[info.param].name); });

TEST(c3d_hostile, BaseFileIsValid) { EXPECT_EQ(parse(base().bytes).trial.frame_count(), 4); }

TEST(c3d_hostile, EveryTruncationIsAParseError) {
  const BuiltC3d b = base();
  for (size_t n = 0; n < b.bytes.size(); ++n) {
    const std::vector<uint8_t> cut(b.bytes.begin(), b.bytes.begin() + static_cast<long>(n));
    try {
      parse(cut);
      ADD_FAILURE() << "truncation to " << n << " bytes was accepted";
    } catch (const ParseError& e) {
      ASSERT_EQ(e.kind(), Position::byte_offset);
      ASSERT_LE(e.where(), b.bytes.size()) << e.what();
      ASSERT_NE(std::string(e.what()).find(kName), std::string::npos);
    }
  }
}

TEST(c3d_hostile, NaNCoordinatesWithValidResidualAreGaps) {
  BuiltC3d b = base();
  put_float(b.bytes, b.data_start + 4, std::nanf(""));  // frame 0, marker A, y
  const C3dReadResult r = parse(b.bytes);
  EXPECT_FALSE(r.trial.is_valid(0, 0));
  EXPECT_TRUE(r.trial.is_valid(0, 1));
  ASSERT_EQ(r.warnings.size(), 1U);
  EXPECT_NO_THROW(r.trial.check());
}

TEST(c3d_hostile, RandomByteFlipsNeverEscapeAsOtherErrors) {
  const BuiltC3d b = base();
  std::mt19937 rng(12345);
  std::uniform_int_distribution<size_t> pos(0, b.bytes.size() - 1);
  std::uniform_int_distribution<int> val(0, 255);
  std::uniform_int_distribution<int> count(1, 6);
  int accepted = 0;
  for (int i = 0; i < 4000; ++i) {
    std::vector<uint8_t> m = b.bytes;
    // Mostly the header and parameter blocks, where the structure lives.
    for (int k = count(rng); k > 0; --k)
      m[i % 2 == 0 ? pos(rng) % b.data_start : pos(rng)] = static_cast<uint8_t>(val(rng));
    try {
      const C3dReadResult r = parse(m);
      r.trial.check();
      ++accepted;
    } catch (const ParseError& e) {
      ASSERT_LE(e.where(), m.size()) << e.what();
    } catch (const std::exception& e) {
      FAIL() << "mutation " << i << " escaped as " << e.what();
    }
  }
  EXPECT_GT(accepted, 0);
}

// corpus/c3d holds small files from the test writer (also the fuzzers' seeds): each reads.
TEST(c3d_hostile, CorpusSeedsRead) {
  for (const char* name : {"seed_intel_float.c3d", "seed_intel_int.c3d", "seed_dec_int.c3d", "seed_mips_float.c3d"}) {
    const C3dReadResult r = read_c3d(test::corpus_file(std::string("c3d/") + name));
    EXPECT_EQ(r.trial.frame_count(), 4) << name;
    EXPECT_EQ(r.trial.marker_names, (std::vector<std::string>{"A", "B"})) << name;
    EXPECT_FALSE(r.trial.is_valid(2, 1)) << name;
    EXPECT_NEAR(r.trial.position(3, 0).x(), 0.007, 1e-7) << name;
  }
}

TEST(c3d_hostile, MissingFileIsIoError) { EXPECT_THROW(read_c3d("/nonexistent/none.c3d"), IoError); }

}  // namespace
}  // namespace msk::io
