#include <cdr/stream.hpp>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <string>

namespace msk::cdr {
namespace fc = eprosima::fastcdr;

struct Reader::Impl {
  fc::FastBuffer buffer;
  fc::Cdr cdr;
  Impl(char* data, size_t size) : buffer(data, size), cdr(buffer, fc::Cdr::DEFAULT_ENDIAN, fc::Cdr::DDS_CDR) {}
};

namespace {
// Fast CDR reads any of its exceptions as "not enough memory" or "bad parameter"; both mean
// the bytes are not the sample asked for, so both become one CdrError at the offset.
template <class F>
void guarded(const Reader& r, F&& f) {
  try {
    f();
  } catch (const fc::exception::Exception& e) {
    throw CdrError("CDR: " + std::string(e.what()) + " at byte " + std::to_string(r.offset()));
  }
}
}  // namespace

Reader::Reader(std::span<const std::byte> bytes) : bytes_(bytes) {
  // Only plain CDR (XCDR1): {0, 0} big endian, {0, 1} little endian. XCDR2 aligns 8-byte
  // members to 4 and would read as garbage with this reader.
  if (bytes.size() < 4)
    throw CdrError("CDR: cut off at byte " + std::to_string(bytes.size()) + ", inside the 4-byte encapsulation header");
  if (bytes[0] != std::byte{0} || static_cast<uint8_t>(bytes[1]) > 1)
    throw CdrError("CDR: encapsulation " + std::to_string(static_cast<unsigned>(bytes[0])) + "," +
                   std::to_string(static_cast<unsigned>(bytes[1])) + " at byte 0 is not plain CDR (XCDR1)");
  // Fast CDR takes a mutable pointer but only reads through it.
  impl_ = std::make_unique<Impl>(const_cast<char*>(reinterpret_cast<const char*>(bytes.data())), bytes.size());
  guarded(*this, [&] { impl_->cdr.read_encapsulation(); });
}
Reader::~Reader() = default;

size_t Reader::offset() const { return impl_ ? impl_->cdr.getSerializedDataLength() : 0; }

void Reader::fail(const char* what) const {
  throw CdrError(std::string("CDR: ") + what + " at byte " + std::to_string(offset()));
}

#define MSK_CDR_READ(T)                                 \
  void Reader::primitive(T& v) {                        \
    guarded(*this, [&] { impl_->cdr.deserialize(v); }); \
  }
MSK_CDR_READ(uint8_t)
MSK_CDR_READ(char)
MSK_CDR_READ(int16_t)
MSK_CDR_READ(uint16_t)
MSK_CDR_READ(int32_t)
MSK_CDR_READ(uint32_t)
MSK_CDR_READ(int64_t)
MSK_CDR_READ(uint64_t)
MSK_CDR_READ(float)
MSK_CDR_READ(double)
#undef MSK_CDR_READ

void Reader::primitive(bool& v) {
  uint8_t raw = 0;
  primitive(raw);
  if (raw > 1) fail("boolean neither 0 nor 1");
  v = raw != 0;
}

void Reader::string(std::string& v) {
  guarded(*this, [&] { impl_->cdr.deserialize(v); });
}

uint32_t Reader::length(size_t min_element_bytes) {
  uint32_t n = 0;
  primitive(n);
  const size_t left = bytes_.size() - offset();
  if (min_element_bytes > 0 && n > left / min_element_bytes)
    fail(("sequence of " + std::to_string(n) + " elements in " + std::to_string(left) + " bytes").c_str());
  return n;
}

template <class T>
void Reader::primitives(T* out, uint32_t n) {
  if (n > 0) guarded(*this, [&] { impl_->cdr.deserializeArray(out, n); });
}
template void Reader::primitives(uint8_t*, uint32_t);
template void Reader::primitives(char*, uint32_t);
template void Reader::primitives(int16_t*, uint32_t);
template void Reader::primitives(uint16_t*, uint32_t);
template void Reader::primitives(int32_t*, uint32_t);
template void Reader::primitives(uint32_t*, uint32_t);
template void Reader::primitives(int64_t*, uint32_t);
template void Reader::primitives(uint64_t*, uint32_t);
template void Reader::primitives(float*, uint32_t);
template void Reader::primitives(double*, uint32_t);

struct Writer::Impl {
  fc::FastBuffer buffer;  // grows as needed
  fc::Cdr cdr{buffer, fc::Cdr::Endianness::LITTLE_ENDIANNESS, fc::Cdr::DDS_CDR};
  /// Writes zeros up to the alignment of a `size`-byte value, counted from after the 4-byte
  /// encapsulation header. Fast CDR aligns by skipping bytes, which leaves whatever the grown
  /// buffer held (earlier samples, freed heap) in the padding; after this it skips none.
  void pad(size_t size) {
    const size_t at = cdr.getSerializedDataLength() - 4;
    for (size_t k = (size - at % size) % size; k > 0; --k) cdr.serialize(uint8_t{0});
  }
};

Writer::Writer() : impl_(std::make_unique<Impl>()) { impl_->cdr.serialize_encapsulation(); }
Writer::~Writer() = default;

#define MSK_CDR_WRITE(T)        \
  void Writer::primitive(T v) { \
    impl_->pad(sizeof(T));      \
    impl_->cdr.serialize(v);    \
  }
MSK_CDR_WRITE(uint8_t)
MSK_CDR_WRITE(char)
MSK_CDR_WRITE(int16_t)
MSK_CDR_WRITE(uint16_t)
MSK_CDR_WRITE(int32_t)
MSK_CDR_WRITE(uint32_t)
MSK_CDR_WRITE(int64_t)
MSK_CDR_WRITE(uint64_t)
MSK_CDR_WRITE(float)
MSK_CDR_WRITE(double)
#undef MSK_CDR_WRITE

void Writer::primitive(bool v) { impl_->cdr.serialize(static_cast<uint8_t>(v ? 1 : 0)); }
// Length (the NUL included), the characters, the NUL: written out here because Fast CDR's
// serialize(std::string) goes through c_str() and so would cut a string at a NUL inside it,
// which the reader keeps.
void Writer::string(const std::string& v) {
  length(v.size() + 1);
  if (!v.empty()) impl_->cdr.serializeArray(v.data(), v.size());
  impl_->cdr.serialize('\0');
}
void Writer::length(size_t n) {
  impl_->pad(sizeof(uint32_t));
  impl_->cdr.serialize(static_cast<uint32_t>(n));
}

template <class T>
void Writer::primitives(const T* v, uint32_t n) {
  if (n == 0) return;
  impl_->pad(sizeof(T));
  impl_->cdr.serializeArray(v, n);
}
template void Writer::primitives(const uint8_t*, uint32_t);
template void Writer::primitives(const char*, uint32_t);
template void Writer::primitives(const int16_t*, uint32_t);
template void Writer::primitives(const uint16_t*, uint32_t);
template void Writer::primitives(const int32_t*, uint32_t);
template void Writer::primitives(const uint32_t*, uint32_t);
template void Writer::primitives(const int64_t*, uint32_t);
template void Writer::primitives(const uint64_t*, uint32_t);
template void Writer::primitives(const float*, uint32_t);
template void Writer::primitives(const double*, uint32_t);

std::vector<std::byte> Writer::bytes() const {
  const auto* p = reinterpret_cast<const std::byte*>(impl_->buffer.getBuffer());
  return {p, p + impl_->cdr.getSerializedDataLength()};
}

}  // namespace msk::cdr
