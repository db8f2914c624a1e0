// C3D parameter section: group and parameter records (see io/c3d.hpp).
#include "c3d_bytes.hpp"
#include "motion_text.hpp"

#include <cctype>

namespace msk::io::c3d_detail {

namespace {

std::string upper(const uint8_t* p, size_t n) {
  std::string s(reinterpret_cast<const char*>(p), n);
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string trim_right(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

struct Pending {
  int group_id = 0;
  C3dParameter parameter;
};

/// Decodes the body of a parameter record (type byte onwards) at `j`; `limit` is the end of
/// the record's room (the next record or the section end).
void decode_body(const Bytes& b, uint64_t record, uint64_t j, uint64_t limit, C3dParameter& p) {
  auto need = [&](uint64_t off, uint64_t n, const char* what) {
    if (off > limit || n > limit - off)
      b.fail(record, std::string("parameter ") + p.name + ": " + what + " (" + std::to_string(n) + " bytes at byte " +
                         std::to_string(off) + ") runs past its record, which ends at byte " + std::to_string(limit));
  };
  need(j, 2, "type and dimension count");
  const int8_t type = b.i8(j, "parameter type");
  if (type != -1 && type != 1 && type != 2 && type != 4)
    b.fail(j, "parameter " + p.name + ": element length " + std::to_string(type) + " is not -1, 1, 2 or 4");
  p.type = static_cast<C3dType>(type);
  const uint8_t ndims = b.u8(j + 1, "dimension count");
  if (ndims > 7) b.fail(j + 1, "parameter " + p.name + ": " + std::to_string(ndims) + " dimensions (at most 7)");
  need(j + 2, ndims, "dimensions");
  uint64_t count = 1;  // at most 255^7 < 2^56: no overflow
  for (uint8_t d = 0; d < ndims; ++d) {
    p.dimensions.push_back(b.u8(j + 2 + d, "dimension"));
    count *= static_cast<uint64_t>(p.dimensions.back());
  }
  const uint64_t elem = type < 0 ? 1 : static_cast<uint64_t>(type);
  const uint64_t data = j + 2 + ndims;
  need(data, count * elem, "data");
  const uint8_t* raw = b.at(data, count * elem, "parameter data");
  if (p.type == C3dType::character) {
    const uint64_t len = ndims == 0 ? 1 : static_cast<uint64_t>(p.dimensions[0]);
    const uint64_t strings = len == 0 ? count : count / len;  // count == 0 when len == 0
    uint64_t n_strings = 1;
    for (uint8_t d = 1; d < ndims; ++d) n_strings *= static_cast<uint64_t>(p.dimensions[d]);
    if (len == 0 && n_strings > 65535)
      b.fail(record, "parameter " + p.name + ": " + std::to_string(n_strings) + " empty strings");
    if (len == 0) p.strings.assign(n_strings, std::string());
    for (uint64_t s = 0; len > 0 && s < strings; ++s)
      p.strings.push_back(trim_right(std::string(reinterpret_cast<const char*>(raw + s * len), len)));
  } else {
    p.numbers.reserve(count);
    for (uint64_t k = 0; k < count; ++k) {
      const uint8_t* e = raw + k * elem;
      if (p.type == C3dType::byte)
        p.numbers.push_back(e[0]);
      else if (p.type == C3dType::int16)
        p.numbers.push_back(b.decode_i16(e));
      else
        p.numbers.push_back(b.decode_f32(e));
    }
  }
  const uint64_t desc = data + count * elem;
  if (desc < limit) {
    const uint8_t dlen = b.u8(desc, "description length");
    if (dlen <= limit - desc - 1)
      p.description = std::string(reinterpret_cast<const char*>(b.at(desc + 1, dlen, "description")), dlen);
  }
}

}  // namespace

std::map<std::string, C3dParameter> parse_parameters(const Bytes& b, uint64_t start, uint64_t end,
                                                     std::vector<std::string>& warnings) {
  std::map<int, std::string> groups;
  std::vector<Pending> pending;
  uint64_t i = start + 4;
  while (i + 2 <= end) {
    const int8_t name_len = b.i8(i, "record name length");
    const int8_t id = b.i8(i + 1, "record group id");
    if (name_len == 0) break;  // end of the records
    if (id == 0) {
      warnings.push_back(warning_at(b, i, "record with group id 0 ends the parameter records"));
      break;
    }
    const uint64_t n = static_cast<uint64_t>(name_len < 0 ? -name_len : name_len);
    if (i + 4 + n > end)
      b.fail(i, "parameter record of " + std::to_string(n) +
                    "-character name runs past the parameter section (ends at byte " + std::to_string(end) + ")");
    const std::string name = upper(b.at(i + 2, n, "record name"), n);
    const int16_t offset = b.i16(i + 2 + n, "next-record offset");
    if (offset < 0) b.fail(i + 2 + n, "record " + name + ": negative next-record offset " + std::to_string(offset));
    const uint64_t next = offset == 0 ? end : i + 2 + n + static_cast<uint64_t>(offset);
    if (offset != 0 && next < i + 4 + n)
      b.fail(i + 2 + n,
             "record " + name + ": next-record offset " + std::to_string(offset) + " points inside the record");
    if (next > end)
      b.fail(i + 2 + n, "record " + name + ": next-record offset " + std::to_string(offset) + " points to byte " +
                            std::to_string(next) + ", past the parameter section (ends at byte " + std::to_string(end) +
                            ")");
    if (id < 0) {
      if (!groups.emplace(-id, name).second)
        warnings.push_back(warning_at(b, i, "group id " + std::to_string(-id) + " defined twice; first kept"));
    } else {
      Pending pp;
      pp.group_id = id;
      pp.parameter.name = name;
      pp.parameter.locked = name_len < 0;
      pp.parameter.byte_offset = i;
      decode_body(b, i, i + 4 + n, next, pp.parameter);
      pending.push_back(std::move(pp));
    }
    if (offset == 0) break;
    i = next;
  }
  std::map<std::string, C3dParameter> out;
  for (auto& pp : pending) {
    const auto g = groups.find(pp.group_id);
    if (g == groups.end()) {
      warnings.push_back(warning_at(b, pp.parameter.byte_offset,
                                    "parameter " + pp.parameter.name + " belongs to group id " +
                                        std::to_string(pp.group_id) + ", which is not defined"));
      pp.parameter.group = "GROUP" + std::to_string(pp.group_id);
    } else {
      pp.parameter.group = g->second;
    }
    const std::string key = pp.parameter.group + ":" + pp.parameter.name;
    const uint64_t at = pp.parameter.byte_offset;
    if (!out.emplace(key, std::move(pp.parameter)).second)
      warnings.push_back(warning_at(b, at, "parameter " + key + " defined twice; first kept"));
  }
  return out;
}

}  // namespace msk::io::c3d_detail

namespace msk::io {

std::string describe(const C3dParameter& p, size_t max_values) {
  static constexpr const char* kTypes[] = {"char", "byte", "int16", "float32"};
  const int t = p.type == C3dType::character ? 0 : p.type == C3dType::byte ? 1 : p.type == C3dType::int16 ? 2 : 3;
  std::string out = p.group + ":" + p.name + " " + kTypes[t] + " [";
  for (size_t i = 0; i < p.dimensions.size(); ++i) out += (i > 0 ? "," : "") + std::to_string(p.dimensions[i]);
  out += "] =";
  const size_t n = p.type == C3dType::character ? p.strings.size() : p.numbers.size();
  for (size_t i = 0; i < n && i < max_values; ++i) {
    if (p.type == C3dType::character) {
      out += " '" + p.strings[i] + "'";
    } else {
      out += " " + motion_detail::format_shortest(p.numbers[i]);
    }
  }
  if (n > max_values) out += " ... (" + std::to_string(n) + " values)";
  return out;
}

}  // namespace msk::io
