#pragma once
/// \file A coordinate trial (OpenSim .mot) played through a model's joints: the model's
/// landmarks, moved by forward kinematics, become virtual markers, so a sweep drives fusion
/// exactly like motion capture.
#include <io/marker_trial.hpp>
#include <io/mot.hpp>
#include <io/osim_model.hpp>
#include <model/patient_model.hpp>

#include <string>
#include <vector>

namespace msk::fusion::source {

/// A landmark used as a virtual marker.
struct VirtualMarker {
  std::string name;                                         ///< the landmark's name (= marker name)
  size_t region = 0;                                        ///< index into model.regions
  Eigen::Vector3d rest_position = Eigen::Vector3d::Zero();  ///< model frame at rest (m)
};

/// The landmarks that become markers, region by region in model order: a region's motion
/// landmarks (motion_landmark = true), or all of its landmarks when it has fewer than 3 motion
/// landmarks (so every region can still be registered). A name already taken by an earlier
/// region is skipped (marker names must be unique; e.g. the femur's copy of HJC).
std::vector<VirtualMarker> virtual_markers(const model::PatientModel& model);

/// How the trial's columns were used.
struct CoordinateMapping {
  std::vector<std::string> used;     ///< .mot columns that are model coordinates
  std::vector<std::string> ignored;  ///< .mot columns the model does not have (e.g. pelvis translations)
  std::vector<std::string> at_rest;  ///< model coordinates the .mot lacks: held at rest_value
};

/// A coordinate trial turned into markers.
struct CoordinateMarkers {
  io::MarkerTrial trial;               ///< one marker per virtual marker, every marker valid
  std::vector<VirtualMarker> markers;  ///< in trial column order
  CoordinateMapping mapping;
};

/// The rate (Hz) of a coordinate trial: `rate_hz` when > 0, else from its times.
/// \throws std::invalid_argument naming coordinates.source when it has no rows, its times,
///   names and values disagree or its times do not increase, or the rate cannot be derived.
double coordinate_trial_rate(const io::CoordinateTrial& coordinates, double rate_hz);

/// Plays `coordinates` (values in rad, as read_mot converts them) through the joints of
/// `model`: for each row, region_motions(model, {column name -> value}) moves every virtual
/// marker's landmark. A column maps to the model coordinate of the same name
/// (model::Coordinate::name); missing coordinates stay at their rest_value. Times are the
/// .mot times; the rate is (rows - 1) / (last time - first time), or `rate_hz` when > 0.
/// \throws std::invalid_argument naming coordinates.source when it has no rows, its times do
///   not increase, the rate cannot be derived (one row, rate_hz 0), the model has no
///   landmarks, no column is a model coordinate, or a value is not finite (row given);
///   model::ModelError from region_motions (a broken region tree).
CoordinateMarkers markers_from_coordinates(const model::PatientModel& model, const io::CoordinateTrial& coordinates,
                                           double rate_hz = 0);

/// Plays `coordinates` through an OpenSim model's own kinematics (kinematics::Multibody: every
/// coordinate, the pelvis's translations and the knee's splines as the model defines them):
/// the model's markers (its MarkerSet) become the markers. A column maps to the coordinate
/// of the same name; the others stay at their defaults. Times and rate as above.
/// \throws std::invalid_argument as above (no markers: the model has none);
///   kinematics::KinematicsError for a model the kinematics cannot use.
CoordinateMarkers markers_from_osim_coordinates(const io::osim::Model& model, const io::CoordinateTrial& coordinates,
                                                double rate_hz = 0);

}  // namespace msk::fusion::source
