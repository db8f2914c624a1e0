#include <cli/share_flags.hpp>

namespace msk::cli {

void ShareFlags::add_to(CLI::App& app) {
  auto* m = app.add_option("--muscles", muscles, "take only these muscles (comma-separated names)");
  auto* s = app.add_option("--shard", shard,
                           "take shard I of N of the muscles (I/N; muscles sorted by name, dealt round-robin)");
  m->excludes(s);
}

model::MuscleShare ShareFlags::share() const {
  if (!muscles.empty()) return model::MuscleShare::parse_names(muscles);
  if (!shard.empty()) return model::MuscleShare::parse_shard(shard);
  return {};
}

}  // namespace msk::cli
