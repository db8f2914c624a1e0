// The muscle share of a per-muscle service (msk-wrapping, msk-fibres): --muscles A,B or
// --shard I/N, one of them at most.
#pragma once

#include <model/muscle_share.hpp>

#include <CLI/CLI.hpp>

#include <string>

namespace msk::cli {

/// The values of --muscles and --shard as given (empty: not given).
struct ShareFlags {
  std::string muscles;  ///< "A,B,C"
  std::string shard;    ///< "I/N"

  /// Adds the two options to `app`, bound to this object, which must outlive the parsing.
  void add_to(CLI::App& app);

  /// The share given (every muscle when neither option was).
  /// \throws std::invalid_argument for a malformed value.
  model::MuscleShare share() const;
};

}  // namespace msk::cli
