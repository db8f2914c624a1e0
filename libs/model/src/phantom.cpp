#include <model/phantom.hpp>
#include <model/shapes.hpp>

#include <cmath>
#include <numbers>

namespace msk::model {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Bone geometry (metres): a flattened ellipsoid pelvis and a capsule femur whose upper
// cap is the femoral head, centred on the hip joint centre.
const Eigen::Vector3d kPelvisCentre(0.0, 0.0, 1.00);
const Eigen::Vector3d kPelvisRadii(0.09, 0.15, 0.07);
const Eigen::Vector3d kHipCentre(0.02, -0.10, 0.90);
const Eigen::Vector3d kKnee(0.0, -0.10, 0.48);
constexpr double kFemurRadius = 0.025;

/// A point on the pelvis surface at polar angle theta (from +z) and azimuth phi (from +x).
Eigen::Vector3d on_pelvis(double theta_deg, double phi_deg, double offset = 0.0) {
  const double t = theta_deg * kDeg, p = phi_deg * kDeg;
  const Eigen::Vector3d unit(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
  const Eigen::Vector3d point = kPelvisCentre + unit.cwiseProduct(kPelvisRadii);
  // Outward normal of the ellipsoid: gradient of sum((x/r)^2).
  const Eigen::Vector3d normal = (point - kPelvisCentre).cwiseQuotient(kPelvisRadii.cwiseProduct(kPelvisRadii));
  return point + offset * normal.normalized();
}

/// A point on the femur shaft at axial fraction s (0 head centre, 1 knee) and angle psi
/// around the shaft (0 anterior, 90 left/medial, -90 lateral).
Eigen::Vector3d on_femur(double s, double psi_deg, double offset = 0.0) {
  const Eigen::Vector3d axis_point = kHipCentre + s * (kKnee - kHipCentre);
  const Eigen::Vector3d w = (kKnee - kHipCentre).normalized();
  const Eigen::Vector3d u = (Eigen::Vector3d::UnitX() - w * w.x()).normalized();  // anterior, across the shaft
  const double p = psi_deg * kDeg;
  const Eigen::Vector3d radial = std::cos(p) * u + std::sin(p) * u.cross(w);  // u x w points left (+y)
  return axis_point + (kFemurRadius + offset) * radial;
}

std::vector<Landmark> pelvis_area(const std::string& name, double theta, double phi) {
  std::vector<Landmark> area;
  for (double dt : {-3.0, 0.0, 3.0})
    for (double dp : {-4.0, 4.0}) area.push_back({name + "_" + std::to_string(area.size()), on_pelvis(theta + dt, phi + dp)});
  return area;
}

std::vector<Landmark> femur_area(const std::string& name, double s, double psi) {
  std::vector<Landmark> area;
  for (double ds : {-0.02, 0.0, 0.02})
    for (double dp : {-15.0, 15.0}) area.push_back({name + "_" + std::to_string(area.size()), on_femur(s + ds, psi + dp)});
  return area;
}

Muscle make_muscle(const std::string& name, const Eigen::Vector3d& origin, const Eigen::Vector3d& insertion,
                   std::vector<Landmark> origin_area, std::vector<Landmark> insertion_area, FibreTemplate tmpl) {
  Muscle m{.name = name,
           .mesh_part = name,
           .origin_region = "pelvis",
           .insertion_region = "femur_r",
           .origin_area = std::move(origin_area),
           .insertion_area = std::move(insertion_area),
           .fibre_template = tmpl};
  m.lines.push_back({.name = name + "_line",
                     .points = {{.region = "pelvis", .position = origin}, {.region = "femur_r", .position = insertion}}});
  return m;
}

void add_muscles(PatientModel& model, const PhantomOptions& o) {
  struct Spec {
    const char* name;
    Eigen::Vector3d origin, insertion;
    std::vector<Landmark> origin_area, insertion_area;
    double radius;
    FibreTemplate tmpl;
  };
  const std::vector<Spec> specs{
      {"iliopsoas_r", on_pelvis(110, -60), on_femur(0.15, 0), pelvis_area("iliopsoas_r_origin", 110, -60),
       femur_area("iliopsoas_r_insertion", 0.15, 0), 0.022, FibreTemplate::parallel},
      {"gluteus_r", on_pelvis(100, -150), on_femur(0.12, -150), pelvis_area("gluteus_r_origin", 100, -150),
       femur_area("gluteus_r_insertion", 0.12, -150), 0.028, FibreTemplate::fanned},
      {"adductor_r", on_pelvis(150, -80), on_femur(0.55, 80), pelvis_area("adductor_r_origin", 150, -80),
       femur_area("adductor_r_insertion", 0.55, 80), 0.02, FibreTemplate::pennate},
  };
  for (const Spec& s : specs) {
    model.meshes.push_back({.name = s.name,
                            .kind = PartKind::muscle,
                            .region = "pelvis",
                            .mesh = spindle_mesh(s.origin, s.insertion, s.radius, o.muscle_rings, o.muscle_segments)});
    model.muscles.push_back(make_muscle(s.name, s.origin, s.insertion, s.origin_area, s.insertion_area, s.tmpl));
  }
  // The one wrapping obstacle: a sphere around the femoral head that the iliopsoas line
  // must pass in front of (+x).
  Muscle& iliopsoas = model.muscles.front();
  iliopsoas.obstacles.push_back({.name = "femoral_head_wrap",
                                 .region = "femur_r",
                                 .shape = ObstacleShape::sphere,
                                 .placement = {Eigen::Quaterniond::Identity(), kHipCentre},
                                 .radii = Eigen::Vector3d(0.035, 0, 0),
                                 .quadrant = 1});
  iliopsoas.lines.front().obstacles = {"femoral_head_wrap"};
}

}  // namespace

PatientModel make_phantom_model(const PhantomOptions& o) {
  PatientModel model{.subject = o.subject, .revision = o.revision, .source = "phantom"};
  Region pelvis{.name = "pelvis"};
  pelvis.landmarks = {{"RASI", on_pelvis(70, -30, 0.01), true}, {"LASI", on_pelvis(70, 30, 0.01), true},
                      {"RPSI", on_pelvis(70, -150, 0.01), true}, {"LPSI", on_pelvis(70, 150, 0.01), true},
                      {"HJC", kHipCentre, false}};
  Region femur{.name = "femur_r", .parent = "pelvis"};
  femur.landmarks = {{"RTHU", on_femur(0.35, -90, 0.03), true}, {"RTHD", on_femur(0.65, -70, 0.03), true},
                     {"RFCL", on_femur(1.0, -90, 0.01), true},  {"RFCM", on_femur(1.0, 90, 0.01), true},
                     {"R_Lat_Epi", on_femur(1.0, -90), false},  {"R_Med_Epi", on_femur(1.0, 90), false},
                     {"HJC", kHipCentre, false}};
  model.regions = {pelvis, femur};
  model.joints.push_back({.name = "hip_r",
                          .kind = JointKind::ball,
                          .parent_region = "pelvis",
                          .child_region = "femur_r",
                          .centre = kHipCentre,
                          .coordinates = {{"hip_flexion_r", -Eigen::Vector3d::UnitY(), -30 * kDeg, 120 * kDeg},
                                          {"hip_adduction_r", Eigen::Vector3d::UnitX(), -50 * kDeg, 30 * kDeg},
                                          {"hip_rotation_r", Eigen::Vector3d::UnitZ(), -40 * kDeg, 40 * kDeg}}});
  model.meshes.push_back({.name = "pelvis",
                          .kind = PartKind::bone,
                          .region = "pelvis",
                          .mesh = ellipsoid_mesh(kPelvisCentre, kPelvisRadii, o.bone_rings, o.bone_segments)});
  model.meshes.push_back({.name = "femur_r",
                          .kind = PartKind::bone,
                          .region = "femur_r",
                          .mesh = capsule_mesh(kHipCentre, kKnee, kFemurRadius, o.bone_rings / 4, o.bone_rings,
                                               o.bone_segments)});
  add_muscles(model, o);
  return model;
}

}  // namespace msk::model
