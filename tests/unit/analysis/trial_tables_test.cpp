// The trial's tables: OpenSim's storage layout read back by the .mot/.sto reader, columns in the
// model's muscle order, 0 for a coordinate a line does not cross and nan for a frame a stage did
// not deliver, strains against rest, and the same bytes whatever order the figures came in.
#include <analysis/trial_tables.hpp>

#include <io/mot.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

namespace msk::analysis {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name) : path(fs::temp_directory_path() / (name + std::to_string(::getpid()))) {
    fs::remove_all(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Two muscles: "psoas" with one line crossing hip_flexion_r and hip_rotation_r, "gmax" with two
// lines, the second crossing only hip_flexion_r; fibres of psoas. Frame f, line k: length
// 0.1 + f/1000 + k/100, moment arms f/10000 and -f/10000.
struct Figures {
  uint64_t frame;
  std::string muscle;
  std::vector<LineFigures> lines;
  std::vector<double> fibres;
};

std::vector<Figures> figures(int frames) {
  std::vector<Figures> out;
  for (int f = 0; f < frames; ++f) {
    const double x = f / 1000.0;
    out.push_back({uint64_t(f),
                   "psoas",
                   {{"psoas_line", 0.1 + x, {{"hip_flexion_r", x / 10}, {"hip_rotation_r", -x / 10}}}},
                   {0.1 + x, 0.2 - x}});
    out.push_back({uint64_t(f),
                   "gmax",
                   {{"gmax1", 0.1 + x, {{"hip_flexion_r", -x / 10}, {"hip_rotation_r", x}}},
                    {"gmax2", 0.11 + x, {{"hip_flexion_r", x}}}},
                   {}});
  }
  return out;
}

TrialTables tables_of(std::vector<Figures> in, bool coordinates = true) {
  TrialTables t("walk", 100.0, 0.5);
  t.set_muscle_order({"psoas", "gmax"});
  for (const auto& f : in) {
    t.add_lines(f.frame, f.muscle, f.lines);
    if (!f.fibres.empty()) t.add_fibres(f.frame, f.muscle, f.fibres, {0.1, 0.2});
    if (coordinates)
      t.add_coordinates(f.frame, {"pelvis_tx", "hip_flexion_r"}, {double(f.frame), std::numbers::pi / 2});
  }
  return t;
}

TEST(TrialTables, MomentArmsAreOpenSimStorageFilesReadBackExactly) {
  const TempDir dir("msk_tables_layout_");
  const auto written = tables_of(figures(5)).write(dir.path);
  EXPECT_EQ(written.frames, 5u);
  EXPECT_EQ(written.missing_cells, 0u);
  const auto file = dir.path / "walk_MuscleAnalysis_MomentArm_hip_flexion_r.sto";
  const std::string text = slurp(file);
  EXPECT_EQ(text.rfind("MomentArm_hip_flexion_r\nversion=1\nnRows=5\nnColumns=4\ninDegrees=no\n", 0), 0u) << text;
  const auto back = io::read_mot(file);
  EXPECT_TRUE(back.warnings.empty()) << back.warnings.front();
  ASSERT_EQ(back.names, (std::vector<std::string>{"psoas_line", "gmax1", "gmax2"}));
  ASSERT_EQ(back.row_count(), 5);
  for (int f = 0; f < 5; ++f) {
    const double x = f / 1000.0;
    EXPECT_EQ(back.times_s[size_t(f)], 0.5 + f / 100.0);
    EXPECT_EQ(back.values(f, 0), x / 10);
    EXPECT_EQ(back.values(f, 1), -x / 10);
    EXPECT_EQ(back.values(f, 2), x);
  }
  // gmax2 does not cross hip_rotation_r: 0, as OpenSim writes a muscle that does not cross.
  const auto rotation = io::read_mot(dir.path / "walk_MuscleAnalysis_MomentArm_hip_rotation_r.sto");
  EXPECT_EQ(rotation.values(3, 2), 0.0);
  EXPECT_EQ(rotation.values(3, 1), 0.003);
  const auto length = io::read_mot(dir.path / "walk_MuscleAnalysis_Length.sto");
  EXPECT_EQ(length.values(4, 2), 0.11 + 0.004);
  // The IK file is in degrees for rotations, metres for translations.
  const auto ik = io::read_mot(dir.path / "walk_ik.mot", {.convert_to_radians = false});
  EXPECT_TRUE(ik.in_degrees_source);
  EXPECT_NEAR(ik.values(0, 1), 90.0, 1e-12);
  EXPECT_EQ(ik.values(3, 0), 3.0);
}

TEST(TrialTables, FibreStrainIsLengthOverRestMinusOneInStoAndCsv) {
  const TempDir dir("msk_tables_fibres_");
  tables_of(figures(3)).write(dir.path);
  const auto strain = io::read_mot(dir.path / "walk_psoas_FibreStrain.sto");
  ASSERT_EQ(strain.names, (std::vector<std::string>{"fibre_000", "fibre_001"}));
  EXPECT_EQ(strain.values(2, 0), (0.1 + 0.002) / 0.1 - 1);
  EXPECT_EQ(strain.values(2, 1), (0.2 - 0.002) / 0.2 - 1);
  const std::string csv = slurp(dir.path / "walk_psoas_FibreLength.csv");
  EXPECT_EQ(csv.rfind("time,fibre_000,fibre_001\n0.5,0.1,0.2\n", 0), 0u) << csv;
  EXPECT_FALSE(fs::exists(dir.path / "walk_gmax_FibreLength.sto")) << "gmax has no fibres";
}

TEST(TrialTables, TheSameFiguresInAnyOrderGiveTheSameBytes) {
  const TempDir a("msk_tables_a_"), b("msk_tables_b_");
  auto in = figures(40);
  const auto first = tables_of(in).write(a.path);
  std::mt19937 shuffle(7);
  std::shuffle(in.begin(), in.end(), shuffle);
  const auto second = tables_of(in).write(b.path);
  ASSERT_EQ(first.files.size(), second.files.size());
  for (size_t k = 0; k < first.files.size(); ++k) {
    EXPECT_EQ(first.files[k].filename(), second.files[k].filename());
    EXPECT_EQ(slurp(first.files[k]), slurp(second.files[k])) << first.files[k];
  }
}

TEST(TrialTables, AFrameAStageDidNotDeliverIsNanAndCounted) {
  const TempDir dir("msk_tables_missing_");
  auto in = figures(4);
  in.erase(in.begin() + 3);  // frame 1 of gmax
  const auto written = tables_of(in, false).write(dir.path);
  const auto length = io::read_mot(dir.path / "walk_MuscleAnalysis_Length.sto", {.allow_non_finite_values = true});
  EXPECT_TRUE(std::isnan(length.values(1, 1)));
  EXPECT_TRUE(std::isnan(length.values(1, 2)));
  EXPECT_FALSE(std::isnan(length.values(1, 0)));
  EXPECT_EQ(written.missing_cells, 2u);
  EXPECT_FALSE(fs::exists(dir.path / "walk_ik.mot")) << "no coordinates, no IK file";
}

TEST(TrialTables, ALineNameTwoMusclesShareIsPrefixedWithItsMuscle) {
  const TempDir dir("msk_tables_names_");
  TrialTables t("walk", 50.0);
  t.add_lines(0, "b", {{"line", 0.2, {}}});
  t.add_lines(0, "a", {{"line", 0.1, {}}, {"own", 0.3, {}}});
  t.write(dir.path);
  const auto length = io::read_mot(dir.path / "walk_MuscleAnalysis_Length.sto");
  EXPECT_EQ(length.names, (std::vector<std::string>{"a_line", "own", "b_line"})) << "no muscle order: by name";
}

TEST(TrialTables, BadInputIsRefusedNamingIt) {
  EXPECT_THROW(TrialTables("two words", 100.0), std::invalid_argument);
  EXPECT_THROW(TrialTables("", 100.0), std::invalid_argument);
  EXPECT_THROW(TrialTables("walk", 0.0), std::invalid_argument);
  EXPECT_THROW(TrialTables("walk", 100.0, std::nan("")), std::invalid_argument);
  TrialTables t("walk", 100.0);
  EXPECT_THROW(t.add_coordinates(0, {"a"}, {1.0, 2.0}), std::invalid_argument);
  try {
    t.add_fibres(7, "psoas", {0.1}, {0.1, 0.2});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("muscle psoas frame 7"), std::string::npos) << e.what();
  }
  EXPECT_THROW(t.add_fibres(0, "psoas", {0.1}, {0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace msk::analysis
