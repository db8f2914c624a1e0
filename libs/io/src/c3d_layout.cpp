// C3D layout: header record, frame count, rates, units, analog interleave, labels.
#include "c3d_layout.hpp"

#include "motion_text.hpp"

#include <cmath>

namespace msk::io::c3d_detail {

namespace {
uint64_t resolve_frames(const Context& c, const Header& h, Layout& l) {
  const uint64_t header_frames = h.last_frame >= h.first_frame ? uint64_t{h.last_frame} - h.first_frame + 1 : 0;
  l.first_frame = h.first_frame;
  const auto point_frames = c.count("POINT:FRAMES");
  const C3dParameter* pf = c.get("POINT:FRAMES");
  uint64_t frames = point_frames.value_or(header_frames);
  if (!point_frames) c.warn(8, "no POINT:FRAMES parameter; the header's frame range is used");
  const bool saturated = point_frames ? (pf->type != C3dType::float32 && frames == 65535) : h.last_frame == 65535;
  if (saturated) {
    if (const auto lf = c.count("POINT:LONG_FRAMES")) {
      frames = *lf;
    } else if (c.count("TRIAL:ACTUAL_END_FIELD", 1) && c.count("TRIAL:ACTUAL_START_FIELD", 1)) {
      const uint64_t start = *c.count("TRIAL:ACTUAL_START_FIELD") + 65536 * *c.count("TRIAL:ACTUAL_START_FIELD", 1);
      const uint64_t end = *c.count("TRIAL:ACTUAL_END_FIELD") + 65536 * *c.count("TRIAL:ACTUAL_END_FIELD", 1);
      if (end < start)
        c.b.fail(c.get("TRIAL:ACTUAL_END_FIELD")->byte_offset, "TRIAL:ACTUAL_END_FIELD precedes ACTUAL_START_FIELD");
      frames = end - start + 1;
      l.first_frame = static_cast<int64_t>(start);
    }
  } else if (point_frames && frames != header_frames) {
    c.warn(6, "header frame range " + std::to_string(h.first_frame) + ".." + std::to_string(h.last_frame) +
                  " disagrees with POINT:FRAMES " + std::to_string(frames) + "; POINT:FRAMES is used");
  }
  return frames;
}

}  // namespace

Header read_header(const Bytes& b) {
  Header h;
  h.points = b.u16(2, "header");
  h.analog_total = b.u16(4, "header");
  h.first_frame = b.u16(6, "header");
  h.last_frame = b.u16(8, "header");
  h.scale = b.f32(12, "header");
  h.data_start = b.u16(16, "header");
  h.analog_per_frame = b.u16(18, "header");
  h.rate = b.f32(20, "header");
  return h;
}

Layout resolve_layout(const Context& c, const Header& h) {
  Layout l;
  const Bytes& b = c.b;
  l.points = c.count("POINT:USED").value_or(h.points);
  if (l.points != h.points)
    c.warn(2,
           "header point count " + std::to_string(h.points) + " disagrees with POINT:USED " + std::to_string(l.points));
  l.scale = c.number("POINT:SCALE").value_or(h.scale);
  const uint64_t scale_at = c.get("POINT:SCALE") ? c.get("POINT:SCALE")->byte_offset : 12;
  if (!std::isfinite(l.scale) || l.scale == 0.0)
    b.fail(scale_at, "POINT:SCALE " + std::to_string(l.scale) + " is zero or not finite");
  l.rate = c.number("POINT:RATE").value_or(h.rate);
  const uint64_t rate_at = c.get("POINT:RATE") ? c.get("POINT:RATE")->byte_offset : 20;
  l.frames = resolve_frames(c, h, l);
  if (!(l.rate > 0.0) || !std::isfinite(l.rate)) {
    if (l.frames > 0) b.fail(rate_at, "POINT:RATE " + std::to_string(l.rate) + " is not a positive number");
    l.rate = 0.0;
  }
  l.data_start_block = c.count("POINT:DATA_START").value_or(h.data_start);
  if (l.data_start_block != h.data_start)
    c.warn(16, "header data start block " + std::to_string(h.data_start) + " disagrees with POINT:DATA_START " +
                   std::to_string(l.data_start_block) + "; POINT:DATA_START is used");
  if (const C3dParameter* u = c.get("POINT:UNITS"); u != nullptr && !u->strings.empty() && !u->strings[0].empty()) {
    l.units = u->strings[0];
    const auto upm = motion_detail::units_per_metre(l.units);
    if (!upm) b.fail(u->byte_offset, "POINT:UNITS '" + l.units + "' is not a length unit (mm, cm, m)");
    l.units_per_metre = *upm;
  } else if (l.points > 0) {
    c.warn(0, "no POINT:UNITS; millimetres assumed");
  }
  // Analog samples interleaved after the points of every frame.
  l.analog_channels = c.count("ANALOG:USED").value_or(h.analog_per_frame > 0 ? h.analog_total / h.analog_per_frame : 0);
  if (l.analog_channels == 0 && h.analog_total != 0)
    c.warn(4, "header announces " + std::to_string(h.analog_total) + " analog values per frame but ANALOG:USED is 0");
  if (l.analog_channels > 0) {
    l.analog_rate = c.number("ANALOG:RATE").value_or(h.analog_per_frame * l.rate);
    const uint64_t at = c.get("ANALOG:RATE") ? c.get("ANALOG:RATE")->byte_offset : 18;
    const double ratio = l.rate > 0.0 ? l.analog_rate / l.rate : 0.0;
    if (!std::isfinite(ratio) || ratio < 0.5 || ratio > 65535.0 || std::fabs(ratio - std::round(ratio)) > 1e-6 * ratio)
      b.fail(at, "ANALOG:RATE " + std::to_string(l.analog_rate) + " is not a whole multiple of POINT:RATE " +
                     std::to_string(l.rate));
    l.analog_per_frame = static_cast<uint64_t>(std::llround(ratio));
    if (h.analog_per_frame != l.analog_per_frame ||
        h.analog_total != ((l.analog_channels * l.analog_per_frame) & 0xFFFF))
      c.warn(4, "header analog words (" + std::to_string(h.analog_total) + " values, " +
                    std::to_string(h.analog_per_frame) + " per channel) disagree with ANALOG:USED " +
                    std::to_string(l.analog_channels) + " x " + std::to_string(l.analog_per_frame) +
                    "; the parameters are used");
  }
  return l;
}

std::vector<std::string> resolve_labels(const Context& c, uint64_t points) {
  std::vector<std::string> labels;
  for (int k = 1; k <= 99 && labels.size() < points; ++k) {
    const std::string key = k == 1 ? "POINT:LABELS" : "POINT:LABELS" + std::to_string(k);
    const C3dParameter* p = c.get(key.c_str());
    if (p == nullptr) break;
    for (const auto& s : p->strings) {
      if (labels.size() == points) break;
      labels.push_back(std::string(motion_detail::trim(s)));
    }
  }
  if (labels.size() < points)
    c.warn(0, "POINT:LABELS names " + std::to_string(labels.size()) + " of " + std::to_string(points) +
                  " points; the rest are named unlabelled_<n>");
  labels.resize(points);
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i].empty()) labels[i] = "unlabelled_" + std::to_string(i + 1);
  return labels;
}

}  // namespace msk::io::c3d_detail
