#pragma once
/// \file Fibre exports (issue 7): fibres as VTP polylines (one file per frame, a .pvd per
/// series, for ParaView), and as an OpenSim model in which every fibre is a PathActuator whose
/// path points are fixed to the muscle's origin or insertion bone.
#include <fibres/fibre_frame.hpp>

#include <io/poly_data.hpp>
#include <io/vtp.hpp>
#include <model/patient_model.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace msk::fibres {

/// The fibres of `frame` as polylines: point f·(M+1) + k is point k of fibre f (m, model
/// frame), line f runs through fibre f's points in order. Point data "fibre" (the fibre index)
/// and "t" (k / M); cell data "length_m" (frame.lengths) and, when `rest_lengths` is given,
/// "rest_length_m" and "strain" (length / rest length − 1).
/// \throws std::invalid_argument naming the problem when frame is inconsistent (fewer than one
///   fibre or segment, points not fibres·(segments+1) columns, a non-finite point, lengths not
///   one per fibre) or rest_lengths is neither empty nor one positive finite length per fibre.
io::PolyLines fibre_polylines(const FibreFrame& frame, const std::vector<double>& rest_lengths = {});

/// Writes fibre_polylines(frame, rest_lengths) to `path` as a .vtp file.
/// \throws std::invalid_argument as fibre_polylines and io::write_vtp_lines (bad options), before
///   the file is created; io::IoError when the file cannot be written.
void write_fibres_vtp(const std::filesystem::path& path, const FibreFrame& frame,
                      const std::vector<double>& rest_lengths = {}, const io::VtpWriteOptions& options = {});

/// A VTP series of one muscle's fibres for ParaView: frame i goes to <dir>/<muscle>/<i>.vtp as
/// it is added, finish() writes <dir>/<muscle>.pvd listing every frame added.
class FibreSeries {
 public:
  /// \param dir the series folder (created by the first add()).
  /// \param muscle the muscle's name: the frames' folder and the .pvd's stem; not empty.
  /// \param rest_lengths one rest length per fibre (m) for the strain, or empty.
  /// \throws std::invalid_argument for an empty muscle name.
  FibreSeries(std::filesystem::path dir, std::string muscle, std::vector<double> rest_lengths = {});

  /// Writes frame number `index` (shown at `time`, s) and records it for the .pvd.
  /// \throws as write_fibres_vtp; std::filesystem::filesystem_error when the folder cannot be
  ///   created.
  void add(uint64_t index, double time, const FibreFrame& frame);

  /// Writes (or rewrites) the .pvd of every frame added so far, in the order added; returns its
  /// path. \throws io::IoError when it cannot be written, std::invalid_argument for a
  ///   non-finite time.
  std::filesystem::path finish() const;

  /// The entries of the frames added so far (files relative to the series folder).
  const std::vector<io::PvdEntry>& entries() const { return entries_; }

 private:
  std::filesystem::path dir_;
  std::string muscle_;
  std::vector<double> rest_lengths_;
  std::vector<io::PvdEntry> entries_;
};

/// One muscle's rest-pose fibres for the .osim export.
struct MuscleFibres {
  std::string muscle;               ///< the model::Muscle's name
  FibreFrame rest;                  ///< rest-pose fibres (model frame, m): fibre f's points rest.point(f, k)
  double blending_parameter = 0.0;  ///< a of the two-bone blending weight w(t) (kinematic.hpp)
};

/// How write_fibres_osim writes the model.
struct OsimExportOptions {
  /// The OpenSim document (3.x or 4.x) the actuators are added to. Empty (default): the model's
  /// source when it names an existing .osim file; when neither, a minimal model is written.
  std::filesystem::path base_document = {};
  /// Write the minimal model even when a base document is given or found.
  bool minimal_model = false;
  /// optimal_force of every PathActuator (N).
  double optimal_force = 1.0;
};

/// The name of fibre f's actuator: "<muscle>_fibre<NNN>", f zero-padded to three digits (more
/// when f >= 1000), f counted from 0.
std::string fibre_actuator_name(const std::string& muscle, int fibre);

/// Writes an OpenSim model in which every fibre f of every muscle is a PathActuator named
/// fibre_actuator_name(muscle, f), with one PathPoint per fibre point k = 0..M, fixed to the
/// muscle's origin region's body when the two-bone blending weight w(k / M) >= 0.5 and to the
/// insertion region's body otherwise. A point's location is in its body's frame:
/// region.rest_pose⁻¹ · point, the region rest pose being the body frame in the model frame.
///
/// With a base document (see OsimExportOptions), the file is that document with the actuators
/// appended to its ForceSet (bodies, joints, muscles and everything else kept; OpenSim 4.x
/// spelling `socket_parent_frame` = /bodyset/<body> when its Version is >= 40000, the 3.x
/// `body` element otherwise); bodies are the regions of the same names. Precondition: each
/// region's rest_pose is its body's frame in the model frame (so for a model made by
/// atlas::patient_model_from_osim, or the LHDL atlas, whose body frames are its mesh frame).
/// Without one it is a minimal OpenSim 4.x model: one body per region (placeholder mass 1 kg,
/// inertia 0.01 kg m²) welded to its parent region's body (the ground for a root region) at
/// its rest pose, and the actuators.
/// \throws std::invalid_argument naming the muscle or region when a muscle is not in the
///   model, a region it names is missing (or has no body in the base document), its fibres
///   are inconsistent (no fibre or segment, points not fibres·(segments+1) columns, a
///   non-finite point), its blending parameter is out of range, a muscle is listed twice, an
///   actuator name is taken in the base document, a region is named as the ground, or
///   optimal_force is not positive and finite.
/// \throws io::IoError when the base document cannot be read or the output written;
///   io::ParseError (file and line) when the base document is not an OpenSim document.
void write_fibres_osim(const std::filesystem::path& out, const model::PatientModel& model,
                       const std::vector<MuscleFibres>& muscles, const OsimExportOptions& options = {});

}  // namespace msk::fibres
