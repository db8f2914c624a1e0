#include <fibres_node/fibre_series_writer.hpp>

#include <cmath>
#include <stdexcept>

namespace msk::fibres {

FibreSeriesWriter::FibreSeriesWriter(std::filesystem::path dir, double rate_hz)
    : dir_(std::move(dir)), rate_hz_(rate_hz) {
  if (!std::isfinite(rate_hz_) || rate_hz_ <= 0)
    throw std::invalid_argument("fibre series: frame rate " + std::to_string(rate_hz_) + " Hz is not positive");
}

FibreSeriesWriter::Series& FibreSeriesWriter::series_for(const FibreResult& r) {
  const uint32_t revision = r.header.model_revision;
  std::lock_guard lock(mutex_);
  const uint32_t first = first_revision_.try_emplace(r.muscle, revision).first->second;
  const std::string name = revision == first ? r.muscle : r.muscle + "_revision" + std::to_string(revision);
  auto& slot = series_[name];
  if (!slot) {
    const auto& rest = r.decomposition->rest().lengths;
    slot = std::make_unique<Series>(FibreSeries(dir_, name, rest));
  }
  return *slot;
}

void FibreSeriesWriter::add(const FibreResult& r) {
  if (!r.frame || !r.decomposition) return;
  Series& s = series_for(r);
  std::lock_guard lock(s.mutex);
  s.files.add(r.header.frame_index, static_cast<double>(r.header.frame_index) / rate_hz_, *r.frame);
}

std::vector<std::filesystem::path> FibreSeriesWriter::finish() const {
  std::lock_guard lock(mutex_);
  std::vector<std::filesystem::path> out;
  for (const auto& [name, s] : series_) {
    std::lock_guard series_lock(s->mutex);
    if (!s->files.entries().empty()) out.push_back(s->files.finish());
  }
  return out;
}

}  // namespace msk::fibres
