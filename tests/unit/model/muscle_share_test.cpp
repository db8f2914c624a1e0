// A replica's share of the muscles: shards dealt from the sorted names cover every muscle
// exactly once whatever the model's order, named shares select by name and report names the
// model lacks, and malformed --shard / --muscles text is refused with the text quoted.
#include <model/muscle_share.hpp>
#include <model/phantom.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

namespace {

using msk::model::MuscleShare;
using msk::model::PatientModel;

PatientModel model_with(const std::vector<std::string>& names) {
  PatientModel m;
  for (const auto& n : names) m.muscles.push_back({.name = n});
  return m;
}

std::vector<std::string> selected(const MuscleShare& share, const PatientModel& m) {
  std::vector<std::string> out;
  for (size_t k : share.select(m)) out.push_back(m.muscles[k].name);
  return out;
}

TEST(MuscleShare, ShardsCoverEveryMuscleExactlyOnce) {
  const auto m = model_with({"psoas", "iliacus", "gluteus_max", "gluteus_med", "rectus_femoris", "sartorius", "tfl"});
  for (int n = 1; n <= 9; ++n) {
    std::multiset<std::string> all;
    for (int i = 1; i <= n; ++i) {
      const auto mine = selected(MuscleShare::shard(i, n), m);
      // Dealt round-robin: no shard has more than one muscle over another.
      EXPECT_GE(mine.size(), m.muscles.size() / static_cast<size_t>(n)) << i << "/" << n;
      EXPECT_LE(mine.size(), (m.muscles.size() + static_cast<size_t>(n) - 1) / static_cast<size_t>(n));
      all.insert(mine.begin(), mine.end());
    }
    EXPECT_EQ(all.size(), m.muscles.size()) << n << " shards";
    for (const auto& mu : m.muscles) EXPECT_EQ(all.count(mu.name), 1u) << mu.name << " in " << n << " shards";
  }
}

TEST(MuscleShare, TheAssignmentDependsOnTheNamesNotTheModelOrder) {
  std::vector<std::string> names{"a1", "b2", "c3", "d4", "e5", "f6"};
  const auto first = model_with(names);
  std::mt19937 rng(7);
  for (int round = 0; round < 5; ++round) {
    std::shuffle(names.begin(), names.end(), rng);
    const auto shuffled = model_with(names);
    for (int i = 1; i <= 3; ++i) {
      auto a = selected(MuscleShare::shard(i, 3), first), b = selected(MuscleShare::shard(i, 3), shuffled);
      std::sort(a.begin(), a.end()), std::sort(b.begin(), b.end());
      EXPECT_EQ(a, b) << "shard " << i << "/3";
    }
  }
  // Sorted a1..f6 dealt over 3: shard 1 has the 1st and 4th names.
  EXPECT_EQ(selected(MuscleShare::shard(1, 3), first), (std::vector<std::string>{"a1", "d4"}));
  EXPECT_EQ(msk::model::shard_of("e5", names, 3), 2);
}

TEST(MuscleShare, SelectIsInModelOrder) {
  const auto m = model_with({"z", "y", "x", "w"});
  EXPECT_EQ(MuscleShare::shard(1, 2).select(m), (std::vector<size_t>{1, 3}));  // w, y
  EXPECT_EQ(MuscleShare().select(m), (std::vector<size_t>{0, 1, 2, 3}));
  EXPECT_TRUE(MuscleShare().all());
  EXPECT_TRUE(MuscleShare::shard(1, 1).all());
  EXPECT_FALSE(MuscleShare::shard(1, 2).all());
}

TEST(MuscleShare, NamedSharesSelectByNameAndReportWhatIsMissing) {
  const auto phantom = msk::model::make_phantom_model();
  ASSERT_GE(phantom.muscles.size(), 2u);
  const auto& a = phantom.muscles[0].name;
  const auto s = MuscleShare::parse_names(a + ",no_such_muscle");
  EXPECT_EQ(selected(s, phantom), std::vector<std::string>{a});
  EXPECT_EQ(s.missing(phantom), std::vector<std::string>{"no_such_muscle"});
  EXPECT_EQ(s.describe(),
            "muscles " + std::min(a, std::string("no_such_muscle")) + "," + std::max(a, std::string("no_such_muscle")));
  EXPECT_TRUE(MuscleShare::shard(2, 3).missing(phantom).empty());
  EXPECT_EQ(MuscleShare::shard(2, 3).describe(), "shard 2/3");
  EXPECT_EQ(MuscleShare().describe(), "all muscles");
}

TEST(MuscleShare, MalformedTextIsRefusedQuoted) {
  for (const char* bad : {"", "1", "1/", "/2", "0/2", "3/2", "1/0", "-1/2", "1/2/3", "a/b", "1 /2", "1/2000"}) {
    try {
      MuscleShare::parse_shard(bad);
      ADD_FAILURE() << "'" << bad << "' was taken";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("shard"), std::string::npos) << e.what();
    }
  }
  for (const char* bad : {"", ",", "a,,b", "a,a", "a,"}) {
    try {
      MuscleShare::parse_names(bad);
      ADD_FAILURE() << "'" << bad << "' was taken";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(MuscleShare::parse_shard("2/2"));
  EXPECT_NO_THROW(MuscleShare::parse_names("a,b"));
}

}  // namespace
