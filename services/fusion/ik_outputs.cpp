#include "ik_outputs.hpp"

#include <io/ik_setup.hpp>
#include <io/mot.hpp>
#include <io/osim.hpp>

#include <cstdio>

namespace msk::fusion::cli {

void IkFiles::add(const FusionFrame& frame, double rate_hz) {
  if (!frame.inverse_kinematics) return;
  const double t = static_cast<double>(frame.frame_index) / rate_hz;
  if (model_->setup && model_->setup->time_range) {
    const auto [from, to] = *model_->setup->time_range;
    if (t < from - 1e-9 || t > to + 1e-9) return;
  }
  record_.add(t, *frame.inverse_kinematics);
}

void IkFiles::write(const std::string& mot, const std::string& marker_errors) const {
  if (!mot.empty()) {
    io::write_mot(mot, record_.motion(), {.in_degrees = true});
    std::printf("msk-fusion: wrote %zu frames of %zu coordinates to %s\n", record_.frames(),
                model_->multibody.coordinates().size(), mot.c_str());
  }
  if (!marker_errors.empty()) {
    io::write_mot(marker_errors, record_.marker_errors(), {.in_degrees = false});
    std::printf("msk-fusion: wrote the marker errors of %zu frames to %s\n", record_.frames(), marker_errors.c_str());
  }
}

}  // namespace msk::fusion::cli
