#include <io/c3d.hpp>
#include <io/marker_file.hpp>
#include <io/trc.hpp>

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace msk::io {

MarkerTrial read_marker_file(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".c3d") return read_c3d(path).trial;
  if (ext == ".trc") return read_trc(path).trial;
  throw std::invalid_argument("'" + path.string() + "' is neither .c3d nor .trc");
}

}  // namespace msk::io
