#pragma once
// Where the real datasets are for the unit tests: $MSK_DATA_ROOT (set by ctest), else
// ../shared/data beside the checkout.
#include <cstdlib>
#include <filesystem>

namespace msk::test_data {

/// The data root (see the file comment).
inline std::filesystem::path data_root() {
  const char* env = std::getenv("MSK_DATA_ROOT");
  return env != nullptr ? std::filesystem::path(env) : std::filesystem::path(MSK_SOURCE_DIR) / ".." / "shared" / "data";
}

}  // namespace msk::test_data
