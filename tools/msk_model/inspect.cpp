#include "inspect.hpp"

#include <geometry/repair.hpp>
#include <geometry/validation.hpp>

#include <ostream>

namespace msk::cli {

int inspect(const model::PatientModel& m, bool repair, bool self_intersections, std::ostream& out) {
  out << "model '" << m.subject << "' revision " << m.revision << " from " << m.source << "\n";
  for (const auto& r : m.regions) {
    out << "region " << r.name << (r.parent.empty() ? "" : " (parent " + r.parent + ")") << ": " << r.landmarks.size()
        << " landmarks\n";
    for (const auto& l : r.landmarks)
      out << "  " << (l.motion_landmark ? "marker   " : "landmark ") << l.name << " [" << l.position.transpose()
          << "] m\n";
  }
  for (const auto& j : m.joints)
    out << "joint " << j.name << ": " << j.parent_region << " -> " << j.child_region << ", " << j.coordinates.size()
        << " coordinates\n";
  for (const auto& mu : m.muscles)
    out << "muscle " << mu.name << ": origin area " << mu.origin_area.size() << " points on " << mu.origin_region
        << ", insertion area " << mu.insertion_area.size() << " points on " << mu.insertion_region << ", "
        << mu.lines.size() << " lines of action, " << mu.obstacles.size() << " obstacles\n";
  int bad = 0;
  for (const auto& part : m.meshes) {
    geometry::TriangleMesh mesh = part.mesh;
    if (repair) {
      const auto r = geometry::repair(mesh);
      out << "mesh " << part.name << ": repair merged " << r.merged_vertices << " vertices, dropped "
          << r.removed_triangles() << " triangles and " << r.unreferenced_vertices << " unused vertices\n";
    }
    const auto report = geometry::validate(mesh, {.self_intersections = self_intersections});
    out << "mesh " << part.name << ":\n" << geometry::to_text(report) << "\n";
    if (!report.closed_two_manifold()) ++bad;
  }
  return bad;
}

}  // namespace msk::cli
