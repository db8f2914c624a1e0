#pragma once
// The LHDL hip model from the shipped atlas manifest and the real data, loaded once per test
// binary (the binary links msk::atlas).
#include <atlas/manifest.hpp>

#include "support/data_root.hpp"

#include <filesystem>

namespace msk::test_data {

/// The LHDL hip model (atlas/lhdl_hip.textproto resolved against data_root()).
inline const model::PatientModel& lhdl_model() {
  static const model::PatientModel m = atlas::resolve_manifest(
      std::filesystem::path(MSK_SOURCE_DIR) / "atlas" / "lhdl_hip.textproto", {.data_root = data_root()});
  return m;
}

}  // namespace msk::test_data
