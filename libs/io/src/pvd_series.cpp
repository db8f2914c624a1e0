// Frame series of VTP files and their .pvd collections.
#include <io/vtp.hpp>

#include <cmath>
#include <stdexcept>

namespace msk::io {

PvdSeries::PvdSeries(std::filesystem::path dir) : dir_(std::move(dir)) {}

std::filesystem::path PvdSeries::add(const std::string& name, uint64_t index, double timestep) {
  if (name.empty() || name.find('/') != std::string::npos)
    throw std::invalid_argument("PvdSeries: series name '" + name + "' is empty or holds '/'");
  if (!std::isfinite(timestep))
    throw std::invalid_argument("PvdSeries: series " + name + " frame " + std::to_string(index) +
                                ": timestep is not finite");
  const auto folder = dir_ / name;
  std::filesystem::create_directories(folder);
  series_[name][index] = timestep;
  return folder / (std::to_string(index) + ".vtp");
}

std::vector<std::filesystem::path> PvdSeries::finish() const {
  std::vector<std::filesystem::path> out;
  for (const auto& [name, frames] : series_) {
    std::vector<PvdEntry> entries;
    entries.reserve(frames.size());
    for (const auto& [index, t] : frames)
      entries.push_back({.timestep = t, .file = std::filesystem::path(name) / (std::to_string(index) + ".vtp")});
    out.push_back(dir_ / (name + ".pvd"));
    write_pvd(out.back(), entries);
  }
  return out;
}

std::map<std::string, size_t> PvdSeries::frame_counts() const {
  std::map<std::string, size_t> out;
  for (const auto& [name, frames] : series_) out[name] = frames.size();
  return out;
}

}  // namespace msk::io
