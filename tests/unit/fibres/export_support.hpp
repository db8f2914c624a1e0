#pragma once
// Helpers of the fibre export tests: straight synthetic fibres, the blending rule written out
// independently, and the actuators of a written .osim read back with tinyxml2.
#include <fibres/fibre_frame.hpp>
#include <model/patient_model.hpp>

#include <gtest/gtest.h>

#include <tinyxml2.h>
#include "support/temp_dir.hpp"

#include <Eigen/Core>

#include <filesystem>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace export_test {

/// `n` straight fibres of `m` segments from a_i = from + i·step to b_i = to + i·step, lengths
/// measured by hand.
inline msk::fibres::FibreFrame straight_fibres(int n, int m, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                               const Eigen::Vector3d& step) {
  msk::fibres::FibreFrame f{.fibres = n, .segments = m};
  f.points.resize(3, n * (m + 1));
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k <= m; ++k) f.point(i, k) = from + i * step + (to - from) * (static_cast<double>(k) / m);
    f.lengths.push_back((to - from).norm());
  }
  return f;
}

/// Whether point k of M follows the origin bone: seed 001's weight a t² − (a+1) t + 1 >= 0.5.
inline bool on_origin(int k, int m, double a) {
  const double t = static_cast<double>(k) / m;
  return a * t * t - (a + 1) * t + 1 >= 0.5;
}

/// One PathPoint as the file holds it: its body (3.x `body` or the last part of the 4.x
/// socket path) and its location.
struct FilePoint {
  std::string body;
  Eigen::Vector3d location = Eigen::Vector3d::Zero();
};

/// Every PathActuator of the ForceSet of the .osim at `path`, by name, with its points.
inline std::map<std::string, std::vector<FilePoint>> file_actuators(const std::filesystem::path& path) {
  std::map<std::string, std::vector<FilePoint>> out;
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(path.string().c_str()), tinyxml2::XML_SUCCESS) << path;
  const auto* model = doc.RootElement() != nullptr ? doc.RootElement()->FirstChildElement("Model") : nullptr;
  const auto* forces = model != nullptr ? model->FirstChildElement("ForceSet") : nullptr;
  const auto* objects = forces != nullptr ? forces->FirstChildElement("objects") : nullptr;
  if (objects == nullptr) {
    ADD_FAILURE() << path << " has no ForceSet objects";
    return out;
  }
  for (const auto* a = objects->FirstChildElement("PathActuator"); a != nullptr;
       a = a->NextSiblingElement("PathActuator")) {
    auto& points = out[a->Attribute("name")];
    const auto* set = a->FirstChildElement("GeometryPath")->FirstChildElement("PathPointSet");
    for (const auto* p = set->FirstChildElement("objects")->FirstChildElement("PathPoint"); p != nullptr;
         p = p->NextSiblingElement("PathPoint")) {
      FilePoint fp;
      if (const auto* socket = p->FirstChildElement("socket_parent_frame")) {
        const std::string s = socket->GetText();
        fp.body = s.substr(s.rfind('/') + 1);
      } else {
        fp.body = p->FirstChildElement("body")->GetText();
      }
      std::istringstream in(p->FirstChildElement("location")->GetText());
      in >> fp.location.x() >> fp.location.y() >> fp.location.z();
      points.push_back(fp);
    }
  }
  return out;
}

/// Expects fibre f of `rest` to be the file's actuator `name`: one point per fibre point, on the
/// origin or insertion region's body by the blending rule, body pose · location = the point.
inline void expect_fibre(const std::vector<FilePoint>& points, const msk::fibres::FibreFrame& rest, int f, double a,
                         const msk::model::Region& origin, const msk::model::Region& insertion) {
  ASSERT_EQ(points.size(), static_cast<std::size_t>(rest.segments + 1));
  for (int k = 0; k <= rest.segments; ++k) {
    const msk::model::Region& r = on_origin(k, rest.segments, a) ? origin : insertion;
    EXPECT_EQ(points[k].body, r.name) << "point " << k;
    EXPECT_LT((r.rest_pose * points[k].location - rest.point(f, k)).norm(), 1e-9) << "point " << k;
  }
}

using TempDir = msk::test_data::TempDir;

}  // namespace export_test
