// VTK XML scalar types and the conversion of an opened DataArray's values.
#include "vtp_array.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <limits>
#include <type_traits>

namespace msk::io::meshio {

namespace {

struct NamedType {
  std::string_view name;
  ScalarType type;
};
constexpr NamedType type_names[] = {
    {"Int8", ScalarType::int8},       {"UInt8", ScalarType::uint8},   {"Int16", ScalarType::int16},
    {"UInt16", ScalarType::uint16},   {"Int32", ScalarType::int32},   {"UInt32", ScalarType::uint32},
    {"Int64", ScalarType::int64},     {"UInt64", ScalarType::uint64}, {"Float32", ScalarType::float32},
    {"Float64", ScalarType::float64},
};

// Calls f(std::type_identity<T>{}) with T the C++ type of `type`.
template <class F>
void visit_type(ScalarType type, F&& f) {
  switch (type) {
    case ScalarType::int8:
      f(std::type_identity<int8_t>{});
      break;
    case ScalarType::uint8:
      f(std::type_identity<uint8_t>{});
      break;
    case ScalarType::int16:
      f(std::type_identity<int16_t>{});
      break;
    case ScalarType::uint16:
      f(std::type_identity<uint16_t>{});
      break;
    case ScalarType::int32:
      f(std::type_identity<int32_t>{});
      break;
    case ScalarType::uint32:
      f(std::type_identity<uint32_t>{});
      break;
    case ScalarType::int64:
      f(std::type_identity<int64_t>{});
      break;
    case ScalarType::uint64:
      f(std::type_identity<uint64_t>{});
      break;
    case ScalarType::float32:
      f(std::type_identity<float>{});
      break;
    case ScalarType::float64:
      f(std::type_identity<double>{});
      break;
  }
}

// An integer value as int64 (UInt64 beyond int64 saturates).
template <class T>
int64_t as_int64(T v) {
  if constexpr (std::is_same_v<T, uint64_t>)
    return v > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()) ? std::numeric_limits<int64_t>::max()
                                                                          : static_cast<int64_t>(v);
  else
    return static_cast<int64_t>(v);
}

}  // namespace

std::optional<ScalarType> parse_scalar_type(std::string_view name) {
  for (const auto& t : type_names)
    if (t.name == name) return t.type;
  return std::nullopt;
}

std::size_t scalar_size(ScalarType t) {
  switch (t) {
    case ScalarType::int8:
    case ScalarType::uint8:
      return 1;
    case ScalarType::int16:
    case ScalarType::uint16:
      return 2;
    case ScalarType::int32:
    case ScalarType::uint32:
    case ScalarType::float32:
      return 4;
    case ScalarType::int64:
    case ScalarType::uint64:
    case ScalarType::float64:
      return 8;
  }
  return 8;
}

bool is_integer(ScalarType t) { return t != ScalarType::float32 && t != ScalarType::float64; }

uint64_t uint_attribute(const VtpFile& file, const tinyxml2::XMLElement& el, const char* attr, uint64_t fallback) {
  const char* v = el.Attribute(attr);
  if (v == nullptr) return fallback;
  const std::string_view s(v);
  uint64_t out = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty())
    file.fail_at(el, std::string("attribute ") + attr + "=\"" + std::string(s.substr(0, 40)) +
                         "\" is not a non-negative integer");
  return out;
}

ScalarType array_type(const VtpFile& file, const tinyxml2::XMLElement& el, std::string_view label) {
  const char* t = el.Attribute("type");
  if (t == nullptr) file.fail_at(el, std::string(label) + ": DataArray has no type attribute");
  const auto type = parse_scalar_type(t);
  if (!type)
    file.fail_at(el, std::string(label) + ": unsupported DataArray type '" + std::string(t).substr(0, 40) + "'");
  return *type;
}

void ArrayData::to_reals(double* dst) const {
  if (ascii_) {
    if (is_integer(type_))
      std::transform(ascii_integers_.begin(), ascii_integers_.end(), dst,
                     [](int64_t v) { return static_cast<double>(v); });
    else
      std::copy(ascii_reals_.begin(), ascii_reals_.end(), dst);
    return;
  }
  visit_type(type_, [&]<class T>(std::type_identity<T>) {
    if constexpr (std::is_same_v<T, double>) {
      if (big_endian_ == (std::endian::native == std::endian::big)) {
        if (count_ > 0) std::memcpy(dst, view_.data(), count_ * sizeof(double));  // dst may be null when empty
        return;
      }
    }
    for (uint64_t i = 0; i < count_; ++i)
      dst[i] = static_cast<double>(load<T>(view_.data() + i * sizeof(T), big_endian_));
  });
}

void ArrayData::to_integers(int64_t* dst) const {
  if (ascii_) {
    std::copy(ascii_integers_.begin(), ascii_integers_.end(), dst);
    return;
  }
  visit_type(type_, [&]<class T>(std::type_identity<T>) {
    if constexpr (std::is_integral_v<T>)
      for (uint64_t i = 0; i < count_; ++i) dst[i] = as_int64(load<T>(view_.data() + i * sizeof(T), big_endian_));
  });
}

uint64_t ArrayData::to_indices(int32_t* dst, int64_t bound, int64_t& bad) const {
  const auto put = [&](uint64_t i, int64_t v) {
    if (v < 0 || v >= bound) {
      bad = v;
      return false;
    }
    dst[i] = static_cast<int32_t>(v);
    return true;
  };
  uint64_t i = 0;
  if (ascii_) {
    for (; i < count_; ++i)
      if (!put(i, ascii_integers_[i])) return i;
    return count_;
  }
  visit_type(type_, [&]<class T>(std::type_identity<T>) {
    if constexpr (std::is_integral_v<T>)
      for (; i < count_; ++i)
        if (!put(i, as_int64(load<T>(view_.data() + i * sizeof(T), big_endian_)))) return;
  });
  return i;
}

}  // namespace msk::io::meshio
