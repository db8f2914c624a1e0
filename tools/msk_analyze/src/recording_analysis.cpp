#include <analysis/recording_analysis.hpp>

#include <bus/topics.hpp>
#include <fibres/export.hpp>
#include <io/error.hpp>
#include <io/vtp.hpp>
#include <recorder/recording.hpp>
#include <wire/cdr.hpp>

#include <stdexcept>

namespace msk::analysis {
namespace {

namespace w = msk::wire;

// The bus carries float coordinates: Float32 points lose nothing, and zlib (fastest) keeps a
// trial's series to a fraction of its raw size.
const io::VtpWriteOptions series_options{.compress = true, .point_precision = io::PointPrecision::float32};

// The model part of a recording: the muscles' order and the rest meshes' triangles.
struct RecordedModel {
  std::optional<w::ModelInfo> info;
  std::map<std::string, w::MeshPart> meshes;       // by part, the newest revision
  std::map<std::string, std::string> muscle_mesh;  // muscle -> its mesh part
  double rate_hz = 0;
  uint64_t messages = 0;

  void read(const recorder::PlaybackSample& s) {
    ++messages;
    const auto& type = s.stream->type_name;
    const auto bytes = std::span<const std::byte>(s.message->data);
    if (type == "msk::ModelInfo") {
      auto i = cdr::decode<w::ModelInfo>(bytes);
      if (!info || i.revision >= info->revision) info = std::move(i);
    } else if (type == "msk::MeshPart") {
      auto m = cdr::decode<w::MeshPart>(bytes);
      auto& kept = meshes[m.part];
      if (kept.part.empty() || m.revision >= kept.revision) kept = std::move(m);
    } else if (type == "msk::MuscleDefinition") {
      const auto d = cdr::decode<w::MuscleDefinition>(bytes);
      muscle_mesh[d.muscle] = d.mesh_part;
    } else if (type == "msk::MarkerSet") {
      rate_hz = cdr::decode<w::MarkerSet>(bytes).frame_rate_hz;
    }
  }
};

std::vector<LineFigures> line_figures(const w::LineOfActionPaths& p) {
  std::vector<LineFigures> out;
  for (const auto& l : p.lines) {
    LineFigures f{.name = l.name, .length_m = l.length, .moment_arms_m = {}};
    for (size_t k = 0; k < std::min(l.moment_arm_coordinates.size(), l.moment_arms.size()); ++k)
      f.moment_arms_m[l.moment_arm_coordinates[k]] = l.moment_arms[k];
    out.push_back(std::move(f));
  }
  return out;
}

// The second pass: every frame's figures into the tables and the VTP series.
struct FrameReader {
  const RecordedModel& model;
  const RecordingAnalysisOptions& options;
  RecordingAnalysis& out;
  io::PvdSeries surfaces, fibres;

  double time(uint64_t frame) const { return out.figures.time_of(frame); }
  bool kept(uint64_t frame) const {
    if (!options.time_range) return true;
    const double t = time(frame), tolerance = 1e-6 / out.rate_hz;
    return t >= (*options.time_range)[0] - tolerance && t <= (*options.time_range)[1] + tolerance;
  }

  void read(const recorder::PlaybackSample& s) {
    const auto& type = s.stream->type_name;
    const auto bytes = std::span<const std::byte>(s.message->data);
    if (type == "msk::JointCentres") {
      const auto j = cdr::decode<w::JointCentres>(bytes);
      if (j.coordinate_names.empty() || !kept(j.header.frame_index)) return;
      out.figures.add_coordinates(j.header.frame_index, j.coordinate_names, j.coordinate_values);
    } else if (type == "msk::LineOfActionPaths") {
      const auto p = cdr::decode<w::LineOfActionPaths>(bytes);
      if (!kept(p.header.frame_index)) return;
      out.figures.add_lines(p.header.frame_index, p.muscle, line_figures(p));
    } else if (type == "msk::DeformedMesh") {
      const auto m = cdr::decode<w::DeformedMesh>(bytes);
      if (!kept(m.header.frame_index)) return;
      surface(m);
    } else if (type == "msk::FibreSet") {
      const auto f = cdr::decode<w::FibreSet>(bytes);
      if (!kept(f.header.frame_index)) return;
      fibre_set(f);
    } else {
      return;
    }
    ++out.samples[s.stream->topic];
  }

  void surface(const w::DeformedMesh& m) {
    if (!options.surfaces) return;
    const std::string where = "muscle/mesh " + m.muscle + " frame " + std::to_string(m.header.frame_index);
    const auto part = model.muscle_mesh.find(m.muscle);
    const auto mesh = part == model.muscle_mesh.end() ? model.meshes.end() : model.meshes.find(part->second);
    if (mesh == model.meshes.end()) return out.problems.push_back(where + ": no rest mesh recorded for the muscle");
    if (m.vertices.size() != mesh->second.vertices.size())
      return out.problems.push_back(where + ": " + std::to_string(m.vertices.size() / 3) + " vertices, the rest mesh " +
                                    std::to_string(mesh->second.vertices.size() / 3));
    io::PolyData data;
    const auto n = static_cast<Eigen::Index>(m.vertices.size() / 3);
    data.mesh.vertices.resize(n, 3);
    for (Eigen::Index i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) data.mesh.vertices(i, k) = m.vertices[static_cast<size_t>(3 * i + k)];
    const auto& t = mesh->second.triangles;
    data.mesh.triangles.resize(static_cast<Eigen::Index>(t.size() / 3), 3);
    for (size_t i = 0; i < t.size() / 3; ++i)
      for (int k = 0; k < 3; ++k) data.mesh.triangles(static_cast<Eigen::Index>(i), k) = static_cast<int>(t[3 * i + k]);
    io::write_vtp(surfaces.add(m.muscle, m.header.frame_index, time(m.header.frame_index)), data, series_options);
  }

  void fibre_set(const w::FibreSet& f) {
    const std::string where = "muscle/fibres " + f.muscle + " frame " + std::to_string(f.header.frame_index);
    const size_t columns = static_cast<size_t>(f.fibre_count) * (f.segment_count + 1);
    if (f.fibre_count == 0 || f.segment_count == 0 || f.points.size() != 3 * columns ||
        f.lengths.size() != f.fibre_count || f.rest_lengths.size() != f.fibre_count)
      return out.problems.push_back(where + ": its counts, points and lengths disagree");
    const std::vector<double> lengths(f.lengths.begin(), f.lengths.end()),
        rest(f.rest_lengths.begin(), f.rest_lengths.end());
    std::map<std::string, std::vector<double>> arms;
    const size_t k = f.moment_arm_coordinates.size();
    if (k > 0 && f.moment_arms.size() != k * f.fibre_count)
      return out.problems.push_back(where + ": " + std::to_string(f.moment_arms.size()) + " moment arms for " +
                                    std::to_string(f.fibre_count) + " fibres and " + std::to_string(k) +
                                    " coordinates");
    for (size_t c = 0; c < k; ++c)
      for (size_t i = 0; i < f.fibre_count; ++i) arms[f.moment_arm_coordinates[c]].push_back(f.moment_arms[i * k + c]);
    try {
      out.figures.add_fibres(f.header.frame_index, f.muscle, lengths, rest, std::move(arms));
    } catch (const std::invalid_argument& e) {
      return out.problems.push_back(where + ": " + e.what());
    }
    if (!options.fibres) return;
    fibres::FibreFrame frame;
    frame.fibres = static_cast<int>(f.fibre_count);
    frame.segments = static_cast<int>(f.segment_count);
    frame.points.resize(3, static_cast<Eigen::Index>(columns));
    for (size_t c = 0; c < columns; ++c)
      for (int k = 0; k < 3; ++k)
        frame.points(k, static_cast<Eigen::Index>(c)) = f.points[3 * c + static_cast<size_t>(k)];
    frame.lengths = lengths;
    io::write_vtp_lines(fibres.add(f.muscle, f.header.frame_index, time(f.header.frame_index)),
                        fibres::fibre_polylines(frame, rest), series_options);
  }
};

}  // namespace

RecordingAnalysis analyse_recording(const std::vector<std::filesystem::path>& files, const std::filesystem::path& dir,
                                    const RecordingAnalysisOptions& options) {
  RecordedModel model;
  recorder::read_recording(files, [&](const recorder::PlaybackSample& s) {
    model.read(s);
    return true;
  });
  const double rate = options.rate_hz > 0 ? options.rate_hz : model.rate_hz;
  if (!(rate > 0))
    throw std::invalid_argument("the recording has no motion/marker_set to take the frame rate from: give the rate");
  RecordingAnalysis out{.rate_hz = rate, .figures = TrialTables(options.trial, rate, options.start_s)};
  if (model.info) {
    out.subject = model.info->subject;
    out.model_revision = model.info->revision;
    out.model_source = model.info->source;
    out.figures.set_muscle_order(model.info->muscles);
  }
  std::filesystem::create_directories(dir);
  FrameReader frames{model, options, out, io::PvdSeries(dir / "surfaces"), io::PvdSeries(dir / "fibres")};
  uint64_t read = 0;
  recorder::read_recording(files, [&](const recorder::PlaybackSample& s) {
    try {
      frames.read(s);
    } catch (const io::IoError&) {
      throw;  // an output that cannot be written ends the analysis
    } catch (const std::exception& e) {
      out.problems.push_back(s.stream->topic + " message " + std::to_string(read) + ": " + e.what());
    }
    if (options.progress) options.progress(++read, model.messages);
    return true;
  });
  out.tables = out.figures.write(dir);
  for (auto& p : frames.surfaces.finish()) out.series.push_back(std::move(p));
  for (auto& p : frames.fibres.finish()) out.series.push_back(std::move(p));
  return out;
}

}  // namespace msk::analysis
