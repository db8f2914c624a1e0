// Patient landmarks: CSV and Slicer markups readers (good files and the malformed corpus), static
// trial averaging (synthetic and the real Vicon / OpenSim trials), sphere fits and hip regressions.
#include <io/c3d.hpp>
#include <io/error.hpp>
#include <io/trc.hpp>
#include <scaling/patient_landmarks.hpp>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <random>
#include <string>

namespace msk::scaling {
namespace {

namespace fs = std::filesystem;

fs::path corpus(const std::string& name) { return fs::path(MSK_TEST_CORPUS_DIR) / name; }

/// A dataset file under MSK_DATA_ROOT (else the checkout's ../shared/data), or an empty path
/// when absent (the test then fails: the data are always present in CI).
fs::path data_file(const std::string& relative) {
  const char* root = std::getenv("MSK_DATA_ROOT");
  const fs::path base = root != nullptr ? fs::path(root) : fs::path(MSK_SOURCE_DIR) / ".." / "shared" / "data";
  const fs::path p = base / relative;
  return fs::exists(p) ? p : fs::path();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Writes `text` to a fresh file in the test temp directory.
fs::path write_temp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(::testing::TempDir()) / "msk_patient_landmarks";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

/// Expects `fn` to throw a ParseError naming `file` at `kind` `where`, with `fragment` in what().
void expect_parse_error(const std::function<void()>& fn, const fs::path& file, io::Position kind, uint64_t where,
                        const std::string& fragment = "") {
  try {
    fn();
    ADD_FAILURE() << "no exception for " << file;
  } catch (const io::ParseError& e) {
    EXPECT_EQ(e.file(), file.string()) << e.what();
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_EQ(e.where(), where) << e.what();
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ParseError, got: " << e.what();
  }
}

// ---------------------------------------------------------------------------------------- CSV

TEST(landmarks_csv, ReadsKindsOffsetsWeightsAndTolerantSyntax) {
  const auto p = write_temp("good.csv",
                            "\xEF\xBB\xBF# patient 7, CT landmarks (mm)\r\n"
                            "\r\n"
                            " Name , X , Y , Z , Kind , Offset , Weight \r\n"
                            "R_ASIS, 10, 20, 30, bony, , 2\r\n"
                            "  # skin marker next\r\n"
                            "\"L_ASIS, skin\",-10,20.5,+3e1,SKIN,9.5,\r\n"
                            "HJC,1,2,3,derived,0,0.5\r\n");
  const PatientLandmarks l = read_landmarks_csv(p, 0.001);
  EXPECT_EQ(l.source, p.string());
  ASSERT_EQ(l.landmarks.size(), 3U);
  const auto* r = l.find("R_ASIS");
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(r->position.isApprox(Eigen::Vector3d(0.010, 0.020, 0.030)));
  EXPECT_EQ(r->kind, LandmarkKind::bony);
  EXPECT_EQ(r->weight, 2.0);
  const auto* s = l.find("L_ASIS, skin");
  ASSERT_NE(s, nullptr);
  EXPECT_TRUE(s->position.isApprox(Eigen::Vector3d(-0.010, 0.0205, 0.030)));
  EXPECT_EQ(s->kind, LandmarkKind::skin);
  EXPECT_DOUBLE_EQ(s->skin_offset_m, 0.0095);
  EXPECT_EQ(s->weight, 1.0);
  EXPECT_EQ(l.find("HJC")->kind, LandmarkKind::derived);
  EXPECT_EQ(l.find("missing"), nullptr);
}

TEST(landmarks_csv, MinimalColumnsDefaultToBonyInMetres) {
  const auto p = write_temp("minimal.csv", "z,y,x,name\n3,2,1,A\n");
  const auto l = read_landmarks_csv(p);
  ASSERT_EQ(l.landmarks.size(), 1U);
  EXPECT_EQ(l.landmarks[0].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(l.landmarks[0].kind, LandmarkKind::bony);
  EXPECT_EQ(l.landmarks[0].skin_offset_m, 0.0);
  EXPECT_EQ(l.landmarks[0].weight, 1.0);
}

TEST(landmarks_csv, CorpusErrorsNameFileAndLine) {
  struct Case {
    const char* file;
    uint64_t line;
    const char* fragment;
  };
  for (const Case& c :
       {Case{"landmarks_missing_column.csv", 4, "expected 4 cells"},
        Case{"landmarks_missing_header_column.csv", 1, "missing column 'z'"},
        Case{"landmarks_nan.csv", 4, "y is not finite"}, Case{"landmarks_duplicate_name.csv", 5, "first on line 2"},
        Case{"landmarks_unknown_kind.csv", 3, "unknown kind 'cartilage'"}}) {
    SCOPED_TRACE(c.file);
    expect_parse_error([&] { read_landmarks_csv(corpus(c.file)); }, corpus(c.file), io::Position::line, c.line,
                       c.fragment);
  }
}

TEST(landmarks_csv, RejectsBadValues) {
  struct Case {
    const char* text;
    uint64_t line;
    const char* fragment;
  };
  for (const Case& c :
       {Case{"name,x,y,z,weight\nA,1,2,3,0\n", 2, "weight must be > 0"},
        Case{"name,x,y,z,weight\nA,1,2,3,-1\n", 2, "weight must be > 0"},
        Case{"name,x,y,z,kind,offset\nA,1,2,3,skin,-2\n", 2, "offset must be >= 0"},
        Case{"name,x,y,z,offset\nA,1,2,3,5\n", 2, "non-skin"}, Case{"name,x,y,z\nA,1,2,inf\n", 2, "z is not finite"},
        Case{"name,x,y,z\nA,1,2,3mm\n", 2, "z is not a number"}, Case{"name,x,y,z\nA,1,2,\n", 2, "empty z"},
        Case{"name,x,y,z\n,1,2,3\n", 2, "empty name"}, Case{"name,x,y,z\n\"A,1,2,3\n", 2, "unterminated"},
        Case{"name,x,y,z,colour\nA,1,2,3,red\n", 1, "unknown column 'colour'"},
        Case{"name,x,x,z\nA,1,2,3\n", 1, "appears twice"}, Case{"name,x,y,z\n", 1, "no landmarks"},
        Case{"# nothing\n\n", 2, "no header"}, Case{"name,x,y,z\nA,1e308,0,0\n", 2, "not finite in metres"}}) {
    SCOPED_TRACE(c.text);
    const auto p = write_temp("bad.csv", c.text);
    // 1e308 mm is representable, 1e308 m times 1000 is not: unit_m 1000 (km) overflows it.
    expect_parse_error([&] { read_landmarks_csv(p, 1000.0); }, p, io::Position::line, c.line, c.fragment);
  }
}

TEST(landmarks_csv, UnreadableFilesAndBadUnitsThrow) {
  EXPECT_THROW(read_landmarks_csv(corpus("no_such_file.csv")), io::IoError);
  EXPECT_THROW(read_landmarks_csv(fs::path(MSK_TEST_CORPUS_DIR)), io::IoError);
  const auto p = write_temp("unit.csv", "name,x,y,z\nA,1,2,3\n");
  EXPECT_THROW(read_landmarks_csv(p, 0.0), std::invalid_argument);
  EXPECT_THROW(read_landmarks_csv(p, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(marker_mapping, ReadsDefaultsAndRejectsDuplicateLandmarks) {
  const auto p = write_temp("mapping.csv",
                            "marker,landmark,kind,offset_mm,weight\n"
                            "RASI,R_ASIS,,12.5,\n"
                            "RFCL,R_Lat_Epi,skin,14,0.5\n"
                            "RHJC,R_HJC,derived,,\n");
  const auto m = read_marker_mapping(p);
  ASSERT_EQ(m.size(), 3U);
  EXPECT_EQ(m[0].marker, "RASI");
  EXPECT_EQ(m[0].landmark, "R_ASIS");
  EXPECT_EQ(m[0].kind, LandmarkKind::skin);  // a static-trial marker sits on the skin
  EXPECT_DOUBLE_EQ(m[0].skin_offset_m, 0.0125);
  EXPECT_EQ(m[1].weight, 0.5);
  EXPECT_EQ(m[2].kind, LandmarkKind::derived);

  const auto dup = write_temp("mapping_dup.csv", "marker,landmark\nRASI,R_ASIS\nRAS2,R_ASIS\n");
  expect_parse_error([&] { read_marker_mapping(dup); }, dup, io::Position::line, 3, "duplicate landmark");
  const auto missing = write_temp("mapping_missing.csv", "marker,kind\nRASI,skin\n");
  expect_parse_error([&] { read_marker_mapping(missing); }, missing, io::Position::line, 1, "missing column");
}

// ----------------------------------------------------------------------------- Slicer markups

constexpr const char* kSchema =
    R"("@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#")";

TEST(slicer_markups, ConvertsLpsMillimetresToRasMetres) {
  const auto p = write_temp("pelvis.mrk.json", std::string("{") + kSchema + R"(,
  "markups": [
    {"type": "Fiducial", "coordinateSystem": "LPS", "coordinateUnits": "mm", "controlPoints": [
      {"id": "1", "label": "R_ASIS", "position": [-120.0, -40.5, 1000.0], "positionStatus": "defined"},
      {"id": "2", "label": "unplaced", "position": [0.0, 0.0, 0.0], "positionStatus": "undefined"},
      {"id": "3", "label": "L_ASIS", "position": [120.0, -40.5, 1000.0]}]},
    {"type": "Fiducial", "coordinateSystem": "RAS",
     "coordinateUnits": {"codeValue": "m", "codingSchemeDesignator": "UCUM", "codeMeaning": "metre"},
     "controlPoints": [{"label": "R_PSIS", "position": [0.05, -0.1, 1.02]}]},
    {"type": "Fiducial", "controlPoints": [{"label": "L_PSIS", "position": [50, 100, 1020]}]}
  ]})");
  const auto l = read_slicer_markups(p);
  EXPECT_EQ(l.source, p.string());
  ASSERT_EQ(l.landmarks.size(), 4U);
  EXPECT_EQ(l.find("unplaced"), nullptr);
  EXPECT_TRUE(l.find("R_ASIS")->position.isApprox(Eigen::Vector3d(0.120, 0.0405, 1.0)));
  EXPECT_TRUE(l.find("L_ASIS")->position.isApprox(Eigen::Vector3d(-0.120, 0.0405, 1.0)));
  EXPECT_TRUE(l.find("R_PSIS")->position.isApprox(Eigen::Vector3d(0.05, -0.1, 1.02)));
  // No coordinateSystem: LPS, as Slicer assumes; no units: mm.
  EXPECT_TRUE(l.find("L_PSIS")->position.isApprox(Eigen::Vector3d(-0.05, -0.1, 1.02)));
  EXPECT_EQ(l.find("R_ASIS")->kind, LandmarkKind::bony);
}

TEST(slicer_markups, CorpusErrorsNameFileAndByteOffset) {
  const auto truncated = corpus("markups_truncated.mrk.json");
  // nlohmann stops at the end of the input: the offset is the file size.
  expect_parse_error([&] { read_slicer_markups(truncated); }, truncated, io::Position::byte_offset,
                     slurp(truncated).size(), "invalid JSON");
  const auto missing = corpus("markups_missing_control_points.mrk.json");
  expect_parse_error([&] { read_slicer_markups(missing); }, missing, io::Position::byte_offset,
                     slurp(missing).find("{\"type\""), "/markups/0: markup without \"controlPoints\"");
  const auto text = corpus("markups_non_numeric_position.mrk.json");
  expect_parse_error([&] { read_slicer_markups(text); }, text, io::Position::byte_offset, slurp(text).find("\"-88.5\""),
                     "/markups/0/controlPoints/1/position/1: not a number");
}

TEST(slicer_markups, RejectsBadStructure) {
  struct Case {
    std::string body;
    std::string at;  // the text whose offset the error must report
    const char* fragment;
  };
  const std::string head = std::string("{") + kSchema + R"(, "markups": [{"controlPoints": [)";
  for (const Case& c : {
           Case{R"({"label": "A", "position": [1, 2]}]}]})", "[1, 2]", "array of 3 numbers"},
           Case{R"({"label": "A", "position": [1, 2, 1e999]}]}]})", "1e999", "number overflow"},
           Case{R"({"label": "A"}]}]})", R"({"label")", "without \"position\""},
           Case{R"({"position": [1, 2, 3]}]}]})", R"({"position")", "without \"label\""},
           Case{R"({"label": "", "position": [1, 2, 3]}]}]})", R"("")", "non-empty string"},
           Case{R"({"label": "A", "position": [1, 2, 3]}, {"label": "A", "position": [1, 2, 3]}]}]})",
                R"("A", "position": [1, 2, 3]}])", "duplicate label 'A' (first at /markups/0/controlPoints/0)"},
           Case{R"({"label": "A", "position": [1, 2, 3], "positionStatus": "maybe"}]}]})", R"("maybe")",
                "positionStatus"},
           Case{R"(]}]})", "[{\"controlPoints\"", "no defined control points"},
           Case{R"(], "coordinateUnits": "inch"}]})", R"("inch")", "unsupported unit 'inch'"},
           Case{R"(], "coordinateSystem": "XYZ"}]})", R"("XYZ")", "expected \"LPS\" or \"RAS\""},
       }) {
    SCOPED_TRACE(c.body);
    const std::string json = head + c.body;
    const auto p = write_temp("bad.mrk.json", json);
    expect_parse_error([&] { read_slicer_markups(p); }, p, io::Position::byte_offset, json.rfind(c.at), c.fragment);
  }
  const auto not_object = write_temp("array.mrk.json", "[1, 2]");
  expect_parse_error([&] { read_slicer_markups(not_object); }, not_object, io::Position::byte_offset, 0, "object");
  const auto no_markups = write_temp("empty.mrk.json", "  {}");
  expect_parse_error([&] { read_slicer_markups(no_markups); }, no_markups, io::Position::byte_offset, 2, "markups");
  EXPECT_THROW(read_slicer_markups(corpus("no_such.mrk.json")), io::IoError);
}

// ------------------------------------------------------------------------------ static trial

/// Two markers over five frames; marker B has a gap in frame 1 and is missing from frame 4.
io::MarkerTrial small_trial() {
  io::MarkerTrial t;
  t.resize(5, 2);
  t.marker_names = {"A", "B"};
  t.source = "synthetic.trc";
  for (Eigen::Index f = 0; f < 5; ++f) {
    t.set_position(f, 0, Eigen::Vector3d(1.0 + 0.1 * static_cast<double>(f), 2, 3));
    if (f != 1 && f != 4) t.set_position(f, 1, Eigen::Vector3d(0, static_cast<double>(f), 0));
  }
  return t;
}

TEST(static_trial, AveragesValidFramesOfTheRange) {
  const io::MarkerTrial t = small_trial();
  const std::vector<MarkerMapping> mapping = {{"B", "R_ASIS", LandmarkKind::skin, 0.012, 2.0},
                                              {"A", "L_ASIS", LandmarkKind::bony}};
  const auto all = landmarks_from_static_trial(t, mapping);
  EXPECT_EQ(all.source, "synthetic.trc");
  ASSERT_EQ(all.landmarks.size(), 2U);
  EXPECT_TRUE(all.find("L_ASIS")->position.isApprox(Eigen::Vector3d(1.2, 2, 3)));
  EXPECT_TRUE(all.find("R_ASIS")->position.isApprox(Eigen::Vector3d(0, (0 + 2 + 3) / 3.0, 0)));  // gaps skipped
  EXPECT_EQ(all.find("R_ASIS")->kind, LandmarkKind::skin);
  EXPECT_EQ(all.find("R_ASIS")->skin_offset_m, 0.012);
  EXPECT_EQ(all.find("R_ASIS")->weight, 2.0);
  const auto part = landmarks_from_static_trial(t, mapping, {.first_frame = 2, .frame_count = 2});
  EXPECT_TRUE(part.find("L_ASIS")->position.isApprox(Eigen::Vector3d(1.25, 2, 3)));
  EXPECT_TRUE(part.find("R_ASIS")->position.isApprox(Eigen::Vector3d(0, 2.5, 0)));
}

TEST(static_trial, RejectsMissingMarkersFewValidFramesAndBadRanges) {
  const io::MarkerTrial t = small_trial();
  const std::vector<MarkerMapping> b = {{"B", "R_ASIS"}};
  auto expect_invalid = [&](const std::vector<MarkerMapping>& m, StaticTrialOptions o, const std::string& fragment) {
    try {
      landmarks_from_static_trial(t, m, o);
      ADD_FAILURE() << "no exception: " << fragment;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("synthetic.trc"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_invalid({{"RASI", "R_ASIS"}}, {}, "marker 'RASI'");
  expect_invalid(b, {.min_valid_fraction = 0.7}, "valid in 3 of the 5");
  expect_invalid(b, {.first_frame = 4, .frame_count = 1}, "valid in 0 of the 1");
  expect_invalid(b, {.first_frame = 5}, "first frame 5");
  expect_invalid(b, {.first_frame = -1}, "first frame -1");
  expect_invalid(b, {.first_frame = 3, .frame_count = 3}, "exceed");
  expect_invalid(b, {.first_frame = 1, .frame_count = std::numeric_limits<int64_t>::max()}, "exceed");
  expect_invalid(b, {.frame_count = -2}, "negative frame count");
  expect_invalid(b, {.min_valid_fraction = std::numeric_limits<double>::quiet_NaN()}, "min_valid_fraction");
  expect_invalid({}, {}, "empty marker mapping");
  expect_invalid({{"A", "X"}, {"B", "X"}}, {}, "mapped twice");
  expect_invalid({{"A", "X", LandmarkKind::skin, -0.01}}, {}, "skin offset");
  expect_invalid({{"A", "X", LandmarkKind::skin, 0, 0}}, {}, "weight");

  io::MarkerTrial broken = small_trial();
  broken.valid.pop_back();
  EXPECT_THROW(landmarks_from_static_trial(broken, b), std::invalid_argument);
  broken = small_trial();
  broken.positions_m(0, 3) = std::numeric_limits<double>::quiet_NaN();  // valid flag left set
  EXPECT_THROW(landmarks_from_static_trial(broken, b), std::invalid_argument);
}

/// The Plug-in-Gait pelvis and femoral condyle markers → the atlas landmark names.
const std::vector<MarkerMapping> kPlugInGait = {{"RASI", "R_ASIS"}, {"LASI", "L_ASIS"},    {"RPSI", "R_PSIS"},
                                                {"LPSI", "L_PSIS"}, {"RFCL", "R_Lat_Epi"}, {"RFCM", "R_Med_Epi"}};

TEST(static_trial, ViconWalkingFirstFramesArePlausible) {
  const auto path = data_file("vicon-walking/walking_1.c3d");
  ASSERT_FALSE(path.empty()) << "dataset missing under MSK_DATA_ROOT";
  const io::C3dReadResult c3d = io::read_c3d(path);
  const auto l = landmarks_from_static_trial(c3d.trial, kPlugInGait, {.frame_count = 20});
  ASSERT_EQ(l.landmarks.size(), kPlugInGait.size());
  for (const auto& p : l.landmarks) EXPECT_TRUE(p.position.allFinite()) << p.name;
  const double asis = (l.find("R_ASIS")->position - l.find("L_ASIS")->position).norm();
  EXPECT_GT(asis, 0.20);
  EXPECT_LT(asis, 0.30);
  const double psis = (l.find("R_PSIS")->position - l.find("L_PSIS")->position).norm();
  EXPECT_GT(psis, 0.03);
  EXPECT_LT(psis, 0.15);
  const double condyles = (l.find("R_Lat_Epi")->position - l.find("R_Med_Epi")->position).norm();
  EXPECT_GT(condyles, 0.06);
  EXPECT_LT(condyles, 0.16);
}

TEST(static_trial, OpenSimStaticTrialIsPlausible) {
  const auto path = data_file("gait2392-subject01/subject01_static.trc");
  ASSERT_FALSE(path.empty()) << "dataset missing under MSK_DATA_ROOT";
  const io::TrcReadResult trc = io::read_trc(path);
  const std::vector<MarkerMapping> mapping = {
      {"R.ASIS", "R_ASIS"}, {"L.ASIS", "L_ASIS"}, {"R.Knee.Lat", "R_Lat_Epi"}, {"R.Knee.Med", "R_Med_Epi"}};
  const auto l = landmarks_from_static_trial(trc.trial, mapping);
  for (const auto& p : l.landmarks) EXPECT_TRUE(p.position.allFinite()) << p.name;
  const double asis = (l.find("R_ASIS")->position - l.find("L_ASIS")->position).norm();
  EXPECT_GT(asis, 0.20);
  EXPECT_LT(asis, 0.30);
  const double knee = (l.find("R_Lat_Epi")->position - l.find("R_Med_Epi")->position).norm();
  EXPECT_GT(knee, 0.06);
  EXPECT_LT(knee, 0.16);
}

// -------------------------------------------------------------------------------- sphere fit

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

/// `n` points on the cap of the sphere (centre, radius) within `half_angle` of +z, with
/// Gaussian noise of `sigma` on each coordinate.
Points cap(const Eigen::Vector3d& centre, double radius, double half_angle, int n, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, sigma > 0 ? sigma : 1);  // a zero deviation is not allowed
  Points p(n, 3);
  for (int i = 0; i < n; ++i) {
    const double cos_t = 1 - u(rng) * (1 - std::cos(half_angle));  // uniform on the cap's area
    const double phi = 2 * M_PI * u(rng);
    const double sin_t = std::sqrt(1 - cos_t * cos_t);
    const Eigen::Vector3d d(sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t);
    const Eigen::Vector3d e = sigma > 0 ? Eigen::Vector3d(noise(rng), noise(rng), noise(rng)) : Eigen::Vector3d::Zero();
    p.row(i) = (centre + radius * d + e).transpose();
  }
  return p;
}

TEST(fit_sphere, RecoversANoisyFemoralHeadCap) {
  const Eigen::Vector3d centre(0.1, -0.08, 0.9);  // a femoral head, patient space (m)
  const SphereFit f = fit_sphere(cap(centre, 0.024, M_PI / 2, 400, 0.0002, 7));
  EXPECT_LT((f.centre - centre).norm(), 0.0005);
  EXPECT_NEAR(f.radius, 0.024, 0.0005);
  EXPECT_GT(f.rms_residual, 0.0001);
  EXPECT_LT(f.rms_residual, 0.0004);
}

TEST(fit_sphere, ExactOnNoiseFreePointsFarFromTheOrigin) {
  const Eigen::Vector3d centre(1500.0, -700.0, 250.0);  // mm, a lab frame far from the sphere
  const SphereFit f = fit_sphere(cap(centre, 24.0, M_PI / 3, 50, 0.0, 3));
  EXPECT_LT((f.centre - centre).norm(), 1e-7);
  EXPECT_NEAR(f.radius, 24.0, 1e-7);
  EXPECT_LT(f.rms_residual, 1e-7);
  // The minimum: four points (a tetrahedron's vertices on the unit sphere).
  Points tetra(4, 3);
  tetra << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  const SphereFit t = fit_sphere(tetra);
  EXPECT_LT(t.centre.norm(), 1e-12);
  EXPECT_NEAR(t.radius, std::sqrt(3.0), 1e-12);
}

TEST(fit_sphere, DegenerateInputsThrow) {
  EXPECT_THROW(fit_sphere(Points::Zero(3, 3)), std::invalid_argument);
  Points same = Points::Constant(6, 3, 0.5);
  EXPECT_THROW(fit_sphere(same), std::invalid_argument);
  Points circle(8, 3);  // coplanar: infinitely many spheres through a circle
  for (int i = 0; i < 8; ++i) circle.row(i) << std::cos(i * M_PI / 4), std::sin(i * M_PI / 4), 2.0;
  EXPECT_THROW(fit_sphere(circle), std::invalid_argument);
  Points line(5, 3);
  for (int i = 0; i < 5; ++i) line.row(i) << i, 2.0 * i, -i;
  EXPECT_THROW(fit_sphere(line), std::invalid_argument);
  Points nan = cap(Eigen::Vector3d::Zero(), 1, 1, 10, 0, 1);
  nan(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fit_sphere(nan), std::invalid_argument);
  nan(3, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(fit_sphere(nan), std::invalid_argument);
}

// ------------------------------------------------------------------------- hip regressions

/// A pose of the pelvis in patient space: rotation and translation.
struct Pose {
  Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  Eigen::Vector3d t = Eigen::Vector3d(0.4, 1.1, -0.3);
  Eigen::Vector3d operator()(const Eigen::Vector3d& local) const { return r * local + t; }
};

TEST(regression_hip_centre, MatchesThePublishedEquationsInAnyPose) {
  // Pelvis frame (x anterior, y up, z right), m: PW = 250 mm, PD = 150 mm, PSIS 90 mm apart.
  const Pose pose;
  const Eigen::Vector3d ra = pose({0, 0, 0.125}), la = pose({0, 0, -0.125});
  const Eigen::Vector3d rp = pose({-0.15, 0, 0.045}), lp = pose({-0.15, 0, -0.045});
  const Eigen::Vector3d harrington_mm(-0.24 * 150 - 9.9, -0.30 * 250 - 10.9, 0.33 * 250 + 7.3);
  const Eigen::Vector3d bell_mm(-0.19 * 250, -0.30 * 250, 0.36 * 250);
  const auto mirror = [](Eigen::Vector3d v) { return Eigen::Vector3d(v.x(), v.y(), -v.z()); };
  EXPECT_TRUE(regression_hip_centre(ra, la, rp, lp, true).isApprox(pose(harrington_mm / 1000), 1e-12));
  EXPECT_TRUE(regression_hip_centre(ra, la, rp, lp, false).isApprox(pose(mirror(harrington_mm) / 1000), 1e-12));
  EXPECT_TRUE(
      regression_hip_centre(ra, la, rp, lp, true, HipRegression::bell1990).isApprox(pose(bell_mm / 1000), 1e-12));
  EXPECT_TRUE(regression_hip_centre(ra, la, rp, lp, false, HipRegression::bell1990)
                  .isApprox(pose(mirror(bell_mm) / 1000), 1e-12));
}

TEST(regression_hip_centre, DegenerateMarkersThrow) {
  const Eigen::Vector3d ra(0, 0, 0.125), la(0, 0, -0.125), rp(-0.15, 0, 0.045), lp(-0.15, 0, -0.045);
  EXPECT_THROW(regression_hip_centre(ra, ra, rp, lp, true), std::invalid_argument);
  EXPECT_THROW(regression_hip_centre(ra, la, rp, rp, true), std::invalid_argument);
  // Mid-PSIS on the ASIS line.
  EXPECT_THROW(regression_hip_centre(ra, la, Eigen::Vector3d(0, 0, 0.2), Eigen::Vector3d(0, 0, -0.1), true),
               std::invalid_argument);
  EXPECT_THROW(regression_hip_centre(ra, la, rp, Eigen::Vector3d(0, std::nan(""), 0), true), std::invalid_argument);
}

TEST(regression_hip_centre, ViconWalkingHipsAreInferiorPosteriorLateralAndMirrored) {
  const auto path = data_file("vicon-walking/walking_1.c3d");
  ASSERT_FALSE(path.empty()) << "dataset missing under MSK_DATA_ROOT";
  const auto l = landmarks_from_static_trial(io::read_c3d(path).trial, kPlugInGait, {.frame_count = 20});
  const Eigen::Vector3d ra = l.find("R_ASIS")->position, la = l.find("L_ASIS")->position;
  const Eigen::Vector3d rp = l.find("R_PSIS")->position, lp = l.find("L_PSIS")->position;
  // The pelvis frame, built here independently of the library.
  const Eigen::Vector3d origin = (ra + la) / 2;
  const Eigen::Vector3d z = (ra - la).normalized();
  const Eigen::Vector3d back = origin - (rp + lp) / 2;
  const Eigen::Vector3d x = (back - back.dot(z) * z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  ASSERT_GT(y.z(), 0.9) << "Vicon lab frame: z is up";
  for (const auto method : {HipRegression::harrington2007, HipRegression::bell1990}) {
    SCOPED_TRACE(method == HipRegression::bell1990 ? "bell1990" : "harrington2007");
    const Eigen::Vector3d right = regression_hip_centre(ra, la, rp, lp, true, method) - origin;
    const Eigen::Vector3d left = regression_hip_centre(ra, la, rp, lp, false, method) - origin;
    EXPECT_LT(right.dot(x), -0.03);  // posterior
    EXPECT_LT(right.dot(y), -0.06);  // inferior
    EXPECT_LT(right.z(), -0.04);     // below mid-ASIS in the lab
    EXPECT_GT(right.dot(z), 0.08);   // lateral, to the right of the midline
    EXPECT_LT(right.dot(z), 0.10);
    // Mirror images across the sagittal plane (through mid-ASIS, normal z).
    EXPECT_LT((left - (right - 2 * right.dot(z) * z)).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace msk::scaling
