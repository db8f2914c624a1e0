// C3D reader: header, parameter-driven layout and the point data section (see io/c3d.hpp).
#include "c3d_layout.hpp"
#include "motion_text.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>

namespace msk::io {

using c3d_detail::Bytes;
using c3d_detail::Context;
using c3d_detail::Header;
using c3d_detail::Layout;
using c3d_detail::read_header;
using c3d_detail::resolve_labels;
using c3d_detail::resolve_layout;
using c3d_detail::warning_at;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void read_points(const Bytes& b, const Layout& l, C3dReadResult& out) {
  const bool fl = l.scale < 0.0;
  const uint64_t word = fl ? 4 : 2;
  const uint64_t frame_bytes = (l.points * 4 + l.analog_channels * l.analog_per_frame) * word;
  const uint64_t start = l.data_start_block > 0 ? (l.data_start_block - 1) * 512 : 0;
  if (start > b.size() && l.frames > 0)
    b.fail(16, "data section starts at byte " + std::to_string(start) + ", past the end of the file");
  const uint64_t room = start <= b.size() ? b.size() - start : 0;
  if (frame_bytes > 0 && l.frames > room / frame_bytes)
    b.fail(start, "data section truncated: " + std::to_string(l.frames) + " frames of " + std::to_string(frame_bytes) +
                      " bytes do not fit in the " + std::to_string(room) + " bytes after the data start");
  if (frame_bytes == 0 && l.frames > b.size())
    b.fail(16, std::to_string(l.frames) + " frames without point or analog data is implausible");
  const auto frames = static_cast<Eigen::Index>(l.frames);
  const auto markers = static_cast<Eigen::Index>(l.points);
  MarkerTrial& t = out.trial;
  std::vector<std::string> names = std::move(t.marker_names);
  t.resize(frames, markers);
  t.marker_names = std::move(names);
  out.residuals_m.assign(static_cast<size_t>(frames * markers), kNaN);
  out.camera_masks.assign(static_cast<size_t>(frames * markers), 0);
  const double abs_scale = std::fabs(l.scale);
  uint64_t non_finite = 0;
  for (Eigen::Index f = 0; f < frames; ++f) {
    t.times_s[static_cast<size_t>(f)] = static_cast<double>(l.first_frame - 1 + f) / l.rate;
    const uint8_t* frame = b.at(start + static_cast<uint64_t>(f) * frame_bytes, frame_bytes, "frame");
    for (Eigen::Index m = 0; m < markers; ++m) {
      const uint8_t* p = frame + static_cast<uint64_t>(m) * 4 * word;
      double xyz[3] = {0.0, 0.0, 0.0};
      for (int k = 0; k < 3; ++k) xyz[k] = fl ? b.decode_f32(p + 4 * k) : b.decode_i16(p + 2 * k) * l.scale;
      const double w = fl ? b.decode_f32(p + 12) : b.decode_i16(p + 6);
      if (!(w >= 0.0)) continue;  // negative (or NaN) residual: a gap
      const bool finite = std::isfinite(xyz[0]) && std::isfinite(xyz[1]) && std::isfinite(xyz[2]);
      if (!finite) {
        ++non_finite;
        continue;
      }
      const auto packed = static_cast<uint32_t>(std::min(w, 32767.0));
      const size_t idx = static_cast<size_t>(f * markers + m);
      t.positions_m.block<1, 3>(f, 3 * m) << xyz[0] / l.units_per_metre, xyz[1] / l.units_per_metre,
          xyz[2] / l.units_per_metre;
      t.valid[idx] = 1;
      out.residuals_m[idx] = (packed & 0xFFU) * abs_scale / l.units_per_metre;
      out.camera_masks[idx] = static_cast<uint8_t>((packed >> 8) & 0x7FU);
    }
  }
  if (non_finite > 0)
    out.warnings.push_back(warning_at(
        b, start,
        std::to_string(non_finite) + " point(s) with a valid residual but non-finite coordinates were taken as gaps"));
}

}  // namespace

const C3dParameter* C3dReadResult::parameter(std::string_view group, std::string_view name) const {
  std::string key = std::string(group) + ":" + std::string(name);
  for (auto& ch : key) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const auto it = parameters.find(key);
  return it == parameters.end() ? nullptr : &it->second;
}

C3dReadResult parse_c3d(std::span<const uint8_t> bytes, const std::string& source_name, const C3dReadOptions& options) {
  Bytes b(bytes, source_name);
  b.need(0, 512, "the 512-byte header");
  const uint8_t param_block = b.u8(0, "header");
  if (b.u8(1, "header") != 0x50)
    b.fail(1, "not a C3D file: key byte is " + std::to_string(b.u8(1, "header")) + ", expected 80 (0x50)");
  if (param_block < 2)
    b.fail(0, "parameter section pointer is block " + std::to_string(param_block) + " (must be 2 or more)");
  const uint64_t pstart = (uint64_t{param_block} - 1) * 512;
  if (pstart + 4 > b.size())
    b.fail(0, "parameter section pointer (block " + std::to_string(param_block) + ", byte " + std::to_string(pstart) +
                  ") is past the end of the file (" + std::to_string(b.size()) + " bytes)");
  const uint8_t processor = b.u8(pstart + 3, "processor type");
  if (processor < 84 || processor > 86)
    b.fail(pstart + 3,
           "unknown processor type " + std::to_string(processor) + " (expected 84 Intel, 85 DEC or 86 MIPS)");
  b.set_processor(static_cast<C3dProcessor>(processor));
  C3dReadResult out;
  out.processor = b.processor();
  const uint8_t blocks = b.u8(pstart + 2, "parameter block count");
  uint64_t pend = pstart + uint64_t{blocks} * 512;
  if (blocks == 0) {
    out.warnings.push_back(
        warning_at(b, pstart + 2, "parameter block count is 0; records are read up to the end marker"));
    pend = std::min<uint64_t>(b.size(), pstart + 255 * 512);
  } else if (pend > b.size()) {
    b.fail(pstart + 2, "parameter section of " + std::to_string(blocks) + " blocks runs past the end of the file (" +
                           std::to_string(b.size()) + " bytes)");
  }
  auto params = c3d_detail::parse_parameters(b, pstart, pend, out.warnings);
  const Context ctx{b, params, out.warnings};
  const Header h = read_header(b);
  const Layout l = resolve_layout(ctx, h);
  if (l.data_start_block <= param_block && (l.frames > 0 || l.points > 0))
    b.fail(16, "data section block " + std::to_string(l.data_start_block) +
                   " is not after the parameter section block " + std::to_string(param_block));
  out.trial.marker_names = resolve_labels(ctx, l.points);
  out.trial.frame_rate_hz = l.rate;
  out.trial.first_frame = l.first_frame;
  out.trial.source = source_name;
  out.float_storage = l.scale < 0.0;
  out.point_scale = l.scale;
  out.point_units = l.units;
  out.analog_channels = static_cast<int>(l.analog_channels);
  out.analog_samples_per_frame = static_cast<int>(l.analog_per_frame);
  out.analog_rate_hz = l.analog_rate;
  out.data_start_byte = l.data_start_block == 0 ? 0 : (l.data_start_block - 1) * 512;
  read_points(b, l, out);
  if (options.keep_parameters) out.parameters = std::move(params);
  return out;
}

C3dReadResult read_c3d(const std::filesystem::path& path, const C3dReadOptions& options) {
  const std::string data = motion_detail::read_whole_file(path);
  return parse_c3d(std::span(reinterpret_cast<const uint8_t*>(data.data()), data.size()), path.string(), options);
}

}  // namespace msk::io
