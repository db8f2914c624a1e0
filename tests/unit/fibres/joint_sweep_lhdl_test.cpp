// The LHDL hip sweeps (flexion, adduction, rotation .mot) in kinematic mode: each muscle's fibre
// moment arms by tendon excursion, printed next to seed 001 Table 2; the mean must lie within
// 1 cm of the seed's, with the seed's sign wherever the seed's mean is at least 1 cm from zero.
#include <atlas/manifest.hpp>
#include <fibres/decomposition.hpp>
#include <fibres/joint_sweep.hpp>
#include <io/mot.hpp>

#include <gtest/gtest.h>

#include "support/data_root.hpp"
#include "support/lhdl_model.hpp"

#include <cstdio>
#include <filesystem>

namespace {

using namespace msk;
namespace fs = std::filesystem;

fibres::SweepPoses poses(const std::string& task) {
  return fibres::sweep_poses(io::read_mot(test_data::data_root() / "lhdl-hip" / "kinematics" / (task + ".mot")));
}

TEST(JointSweepLhdl, MomentArmsNextToSeedTable2) {
  std::vector<fibres::FibreFrame> rest;
  for (const auto& muscle : test_data::lhdl_model().muscles)
    rest.push_back(fibres::rest_frame(fibres::decompose(test_data::lhdl_model().find_mesh(muscle.mesh_part)->mesh,
                                                        muscle.origin_area, muscle.insertion_area,
                                                        {.fibres = 100, .segments = 15})));
  std::printf("%-14s %-18s | %-28s | %-28s\n", "task", "muscle", "ours min / max / mean (sd) cm",
              "seed 001 min / max / mean (sd)");
  for (const std::string task : {"hip_flexion", "hip_adduction", "hip_rotation"}) {
    const auto sweep_poses = poses(task);
    std::vector<fibres::MuscleSweep> sweeps;
    for (size_t i = 0; i < test_data::lhdl_model().muscles.size(); ++i) {
      const auto& muscle = test_data::lhdl_model().muscles[i];
      sweeps.push_back(fibres::sweep_muscle(test_data::lhdl_model(), muscle, rest[i],
                                            fibres::seed_blending_parameter(muscle.name), sweep_poses, task + "_r"));
      const auto ours = fibres::summarise(sweeps.back());
      const auto seed = fibres::seed_table2(muscle.name, task);
      ASSERT_TRUE(seed.has_value()) << muscle.name;
      std::printf("%-14s %-18s | %5.1f / %5.1f / %5.1f (%.1f)      | %5.1f / %5.1f / %5.1f (%.1f)\n", task.c_str(),
                  muscle.name.c_str(), 100 * ours.min, 100 * ours.max, 100 * ours.mean, 100 * ours.sd, 100 * seed->min,
                  100 * seed->max, 100 * seed->mean, 100 * seed->sd);
      if (std::abs(seed->mean) >= 0.01) {
        EXPECT_GT(ours.mean * seed->mean, 0) << muscle.name << " " << task << ": the moment arm has the wrong sign";
      }
      EXPECT_LE(std::abs(ours.mean - seed->mean), 0.01) << muscle.name << " " << task << ": mean off by over 1 cm";
    }
    const auto dir = fs::temp_directory_path() / "msk_joint_sweep_test";
    fs::create_directories(dir);
    fibres::write_sweep_csv(dir / (task + ".csv"), sweeps);
    fibres::write_moment_arm_svg(dir / (task + ".svg"), sweeps, "LHDL " + task);
    EXPECT_GT(fs::file_size(dir / (task + ".csv")), 1000u);
  }
}

}  // namespace
