#pragma once
/// \file The muscles one replica of a per-muscle service (wrapping, fibres) takes: all of them,
/// a named list, or shard I of N. Shards are assigned from the muscle names alone (sorted by
/// name, dealt round-robin), so every replica of a deployment agrees without talking to the
/// others, and consumers see the union of the shards as from one process.
#include <model/patient_model.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace msk::model {

class MuscleShare {
 public:
  /// Every muscle of the model.
  MuscleShare() = default;

  /// The muscles named, in any order. \throws std::invalid_argument for an empty list, an
  /// empty name or a name given twice.
  static MuscleShare named(std::vector<std::string> names);
  /// Shard `index` (1-based) of `count`. \throws std::invalid_argument unless
  /// 1 <= index <= count <= 1024.
  static MuscleShare shard(int index, int count);
  /// Parses "I/N" (as `--shard` takes it). \throws std::invalid_argument quoting the text.
  static MuscleShare parse_shard(std::string_view text);
  /// Parses "A,B,C" (as `--muscles` takes it). \throws std::invalid_argument quoting the text.
  static MuscleShare parse_names(std::string_view text);

  /// True for the share of every muscle.
  bool all() const noexcept { return names_.empty() && count_ == 1; }
  /// The positions in `model.muscles` of the muscles in this share, in model order.
  std::vector<size_t> select(const PatientModel& model) const;
  /// The names this share lists that `model` has no muscle of (empty for shards).
  std::vector<std::string> missing(const PatientModel& model) const;
  /// "all muscles", "shard 1/2" or "muscles A,B".
  std::string describe() const;

 private:
  std::vector<std::string> names_;  ///< sorted; empty unless named
  int index_ = 1, count_ = 1;       ///< shard index (1-based) and count
};

/// The shard (1-based, of `count`) that takes `muscle` among `names` (every muscle name of
/// the model): its position in name order, dealt round-robin.
/// \throws std::invalid_argument when `muscle` is not among `names` or count < 1.
int shard_of(const std::string& muscle, std::vector<std::string> names, int count);

}  // namespace msk::model
