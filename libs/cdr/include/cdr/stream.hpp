#pragma once
/// \file Plain CDR (XCDR1, the encapsulation header first) read from bytes and written to
/// bytes, for the types tools/idlgen generates: `decode<T>` and `encode(T)` below, with the
/// generated `read_struct` / `write_struct` of each type found by argument-dependent lookup.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace msk::cdr {

/// Bytes that are not a sample of the type asked for: cut off, a length past the end, an
/// encapsulation other than plain CDR. The message names the byte offset.
class CdrError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads primitives, strings and lengths in order from one serialized sample.
class Reader {
 public:
  /// Reads the encapsulation header of `bytes` (which must outlive the reader).
  /// \throws CdrError when it is shorter than the header or not plain CDR (XCDR1, either endianness).
  explicit Reader(std::span<const std::byte> bytes);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  void primitive(bool& v);
  void primitive(uint8_t& v);
  void primitive(char& v);
  void primitive(int16_t& v);
  void primitive(uint16_t& v);
  void primitive(int32_t& v);
  void primitive(uint32_t& v);
  void primitive(int64_t& v);
  void primitive(uint64_t& v);
  void primitive(float& v);
  void primitive(double& v);
  void string(std::string& v);
  /// A sequence length, checked against the bytes left: every element takes at least
  /// `min_element_bytes` on the wire. \throws CdrError when the sequence cannot fit.
  uint32_t length(size_t min_element_bytes);
  /// `n` primitives of one kind in a row (aligned as one), into `out`.
  template <class T>
  void primitives(T* out, uint32_t n);
  /// Bytes consumed so far, the header included.
  size_t offset() const;

 private:
  [[noreturn]] void fail(const char* what) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::span<const std::byte> bytes_;
};

/// Writes a little-endian plain CDR sample, the encapsulation header first.
class Writer {
 public:
  Writer();
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  void primitive(bool v);
  void primitive(uint8_t v);
  void primitive(char v);
  void primitive(int16_t v);
  void primitive(uint16_t v);
  void primitive(int32_t v);
  void primitive(uint32_t v);
  void primitive(int64_t v);
  void primitive(uint64_t v);
  void primitive(float v);
  void primitive(double v);
  void string(const std::string& v);
  void length(size_t n);
  template <class T>
  void primitives(const T* v, uint32_t n);
  /// The sample written so far.
  std::vector<std::byte> bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

template <class T>
void read(Reader& in, T& v);
template <class T>
void write(Writer& out, const T& v);

namespace detail {
template <class T>
struct is_std_array : std::false_type {};
template <class T, size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};
template <class T>
struct is_vector : std::false_type {};
template <class T>
struct is_vector<std::vector<T>> : std::true_type {};
template <class T>
constexpr bool bulk = std::is_arithmetic_v<T> && !std::is_same_v<T, bool>;
}  // namespace detail

/// Reads one value of a generated type or of a member type (primitive, enum, string, array,
/// sequence). \throws CdrError.
template <class T>
void read(Reader& in, T& v) {
  if constexpr (std::is_enum_v<T>) {
    uint32_t raw = 0;
    in.primitive(raw);
    v = static_cast<T>(raw);
  } else if constexpr (std::is_arithmetic_v<T>) {
    in.primitive(v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    in.string(v);
  } else if constexpr (detail::is_std_array<T>::value) {
    for (auto& e : v) read(in, e);
  } else if constexpr (detail::is_vector<T>::value) {
    using E = typename T::value_type;
    const uint32_t n = in.length(std::is_arithmetic_v<E> ? sizeof(E) : 1);
    v.resize(n);
    if constexpr (detail::bulk<E>)
      in.primitives(v.data(), n);
    else
      for (uint32_t i = 0; i < n; ++i) {
        E e{};
        read(in, e);
        v[i] = std::move(e);
      }
  } else {
    read_struct(in, v);  // generated beside the type, found by ADL
  }
}

/// Writes one value (see read).
template <class T>
void write(Writer& out, const T& v) {
  if constexpr (std::is_enum_v<T>) {
    out.primitive(static_cast<uint32_t>(v));
  } else if constexpr (std::is_arithmetic_v<T>) {
    out.primitive(v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    out.string(v);
  } else if constexpr (detail::is_std_array<T>::value) {
    for (const auto& e : v) write(out, e);
  } else if constexpr (detail::is_vector<T>::value) {
    using E = typename T::value_type;
    out.length(v.size());
    if constexpr (detail::bulk<E>)
      out.primitives(v.data(), static_cast<uint32_t>(v.size()));
    else
      for (const auto& e : v) write(out, static_cast<const E&>(e));
  } else {
    write_struct(out, v);
  }
}

/// The sample of type T in `bytes`. \throws CdrError naming the offset.
template <class T>
T decode(std::span<const std::byte> bytes) {
  Reader in(bytes);
  T v{};
  read(in, v);
  return v;
}

/// `v` as a little-endian plain CDR sample.
template <class T>
std::vector<std::byte> encode(const T& v) {
  Writer out;
  write(out, v);
  return out.bytes();
}

}  // namespace msk::cdr
