#include <deploy/programs.hpp>

namespace msk::deploy {

const std::vector<Program>& programs() {
  static const std::vector<Program> all{
      {"msk-scaling", "scaling", false, "scales an atlas to a patient and publishes the model (--publish)"},
      {"msk-model", "model", false, "publishes a model bundle, manifest or the phantom (publish)"},
      {"msk-motion-source", "source", false, "streams a marker trial as live motion"},
      {"msk-fusion", "fusion", false, "markers in, region poses and joint centres out", false, true},
      {"msk-wrapping", "wrapping", false, "region poses in, lines of action and deformed muscles out", true, true},
      {"msk-fibres", "fibres", false, "deformed muscles or region poses in, fibres out", true, true},
      {"msk-viewer", "viewer", true, "the pipeline in a browser"},
      {"msk-bag", "recorder", false, "records topics to MCAP (record) or plays them back (play)"},
  };
  return all;
}

const Program* find_program(const std::string& name) {
  for (const auto& p : programs())
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace msk::deploy
