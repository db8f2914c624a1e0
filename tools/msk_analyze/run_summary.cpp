#include "run_summary.hpp"

#include <io/error.hpp>

#include <fstream>

namespace msk::analysis::cli {
namespace {

nlohmann::json names(const std::vector<std::filesystem::path>& files, const std::filesystem::path& base) {
  auto out = nlohmann::json::array();
  for (const auto& f : files) out.push_back(std::filesystem::relative(f, base).generic_string());
  return out;
}

}  // namespace

void write_summary(const std::filesystem::path& path, const RecordingAnalysis& r,
                   const std::vector<std::filesystem::path>& plots, const nlohmann::json& run) {
  const auto base = path.parent_path();
  nlohmann::json j;
  j["trial"] = r.figures.trial();
  j["rate_hz"] = r.rate_hz;
  j["model"] = {{"subject", r.subject}, {"revision", r.model_revision}, {"source", r.model_source}};
  j["frames"] = r.tables.frames;
  j["muscles"] = r.figures.muscles();
  j["samples"] = r.samples;
  j["missing_cells"] = r.tables.missing_cells;
  j["problems"] = r.problems;
  j["tables"] = names(r.tables.files, base);
  j["series"] = names(r.series, base);
  j["plots"] = names(plots, base);
  j["run"] = run;
  std::ofstream out(path, std::ios::binary);
  out << j.dump(2) << '\n';
  if (!out.flush()) throw io::IoError(path.string() + ": cannot be written");
}

}  // namespace msk::analysis::cli
