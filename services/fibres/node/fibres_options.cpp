#include <fibres_node/fibres_options.hpp>

#include <limits>
#include <stdexcept>
#include <string>

namespace msk::fibres {
namespace {

/// `override_value` when non-zero, else the model's `value`, checked to fit an int.
int count_of(int override_value, uint32_t value, const model::Muscle& muscle, const char* what) {
  if (override_value != 0) return override_value;
  if (value > static_cast<uint32_t>(std::numeric_limits<int>::max()))
    throw std::invalid_argument("muscle " + muscle.name + ": " + what + " " + std::to_string(value) +
                                " is out of range");
  return static_cast<int>(value);
}

}  // namespace

const char* to_string(FibreMode mode) { return mode == FibreMode::kinematic ? "kinematic" : "embedded"; }

FibreMode parse_fibre_mode(std::string_view name) {
  if (name == "embedded") return FibreMode::embedded;
  if (name == "kinematic") return FibreMode::kinematic;
  throw std::invalid_argument("fibre mode '" + std::string(name) + "' is not embedded or kinematic");
}

TemplateKind template_kind(model::FibreTemplate kind) {
  switch (kind) {
    case model::FibreTemplate::parallel:
      return TemplateKind::parallel;
    case model::FibreTemplate::pennate:
      return TemplateKind::pennate;
    case model::FibreTemplate::curved:
      return TemplateKind::curved;
    case model::FibreTemplate::fanned:
      return TemplateKind::fanned;
  }
  return TemplateKind::parallel;
}

DecompositionOptions decomposition_options(const model::Muscle& muscle, const FibresNodeOptions& options) {
  DecompositionOptions out = options.decomposition;
  out.fibres = count_of(options.fibres, muscle.fibre_count, muscle, "fibre count");
  out.segments = count_of(options.segments, muscle.fibre_segments, muscle, "fibre segments");
  out.kind = options.template_kind.value_or(template_kind(muscle.fibre_template));
  return out;
}

}  // namespace msk::fibres
