#include "vtp_array.hpp"

#include "base64.hpp"
#include "mesh_text.hpp"
#include "zlib_blocks.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <limits>
#include <type_traits>

namespace msk::io::meshio {

namespace {

uint64_t count_newlines(std::string_view text, std::size_t upto) {
  return static_cast<uint64_t>(
      std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(std::min(upto, text.size())), '\n'));
}

const char* element_text(const tinyxml2::XMLElement& el) {
  const char* t = el.GetText();
  return t == nullptr ? "" : t;
}

// The raw (still file-order) bytes of a binary array, and how to name positions in it.
struct Payload {
  std::vector<std::byte> owned;
  Bytes view;
};

class ArrayReader {
 public:
  ArrayReader(const VtpFile& file, const tinyxml2::XMLElement& el, const std::string& label)
      : file_(file), el_(el), label_(label) {}

  [[noreturn]] void fail(const std::string& reason) const { file_.fail_at(el_, label_ + ": " + reason); }

  Payload binary(ScalarType type, uint64_t count) {
    uint64_t needed = 0;
    if (!checked_mul(count, scalar_size(type), needed)) fail(std::to_string(count) + " values overflow");
    const char* format = el_.Attribute("format");
    if (format == nullptr) fail("DataArray has no format attribute");
    std::string_view fmt(format);
    std::vector<std::byte> decoded;
    Bytes data;
    if (fmt == "binary") {
      const std::string_view text = element_text(el_);
      try {
        base64_decode(text, decoded);
      } catch (const Base64Error& e) {
        file_.fail_line(static_cast<uint64_t>(el_.GetLineNum()) + count_newlines(text, e.offset),
                        label_ + ": " + e.what());
      }
      data = decoded;
      mode_ = Mode::inline_text;
    } else if (fmt == "appended") {
      if (!file_.has_appended) fail("format=\"appended\" but the file has no AppendedData section");
      const uint64_t offset = uint_attribute(file_, el_, "offset", std::numeric_limits<uint64_t>::max());
      if (offset > file_.appended.size())
        fail("offset " + std::to_string(offset) + " lies beyond the appended data (" +
             std::to_string(file_.appended.size()) + " bytes)");
      base_ = file_.appended_file_offset + offset;
      if (file_.appended_base64) {
        const auto next = std::upper_bound(file_.appended_offsets.begin(), file_.appended_offsets.end(), offset);
        const uint64_t end = next == file_.appended_offsets.end() ? file_.appended.size()
                                                                  : std::min<uint64_t>(*next, file_.appended.size());
        const std::string_view text = as_chars(file_.appended.subspan(offset, end - offset));
        try {
          base64_decode(text, decoded);
        } catch (const Base64Error& e) {
          throw ParseError(file_.name, Position::byte_offset, base_ + e.offset, label_ + ": " + e.what());
        }
        data = decoded;
        mode_ = Mode::appended_base64;
      } else {
        data = file_.appended.subspan(offset);
        mode_ = Mode::appended_raw;
      }
    } else {
      fail("unknown DataArray format '" + std::string(fmt) + "'");
    }
    return unpack(data, std::move(decoded), needed, count, type);
  }

  // Parses exactly `count` numbers: integers for integer types, else reals (Float32 ones
  // rounded to float, as binary Float32 data would be).
  void ascii(ScalarType type, uint64_t count, std::vector<double>& reals, std::vector<int64_t>& integers) {
    const std::string_view text = element_text(el_);
    if (count > (text.size() + 1) / 2)
      fail("declares " + std::to_string(count) + " values but its text has only " + std::to_string(text.size()) +
           " characters");
    TextCursor cur(text, file_.name, static_cast<uint64_t>(el_.GetLineNum()));
    const bool integer = is_integer(type);
    if (integer)
      integers.reserve(static_cast<std::size_t>(count));
    else
      reals.reserve(static_cast<std::size_t>(count));
    const std::string what = label_ + " value";
    for (uint64_t i = 0; i < count; ++i) {
      const std::string_view tok = cur.token();
      if (tok.empty()) cur.fail(label_ + ": expected " + std::to_string(count) + " values, found " + std::to_string(i));
      if (integer) {
        integers.push_back(cur.to_integer(tok, what));
      } else {
        const double v = cur.to_real(tok, what);
        reals.push_back(type == ScalarType::float32 ? static_cast<double>(narrow_float(v)) : v);
      }
    }
    if (!cur.token().empty()) cur.fail(label_ + ": more than the " + std::to_string(count) + " values expected");
  }

 private:
  enum class Mode : uint8_t { inline_text, appended_raw, appended_base64 };

  [[noreturn]] void fail_local(std::size_t local, const std::string& reason) const {
    if (mode_ == Mode::inline_text) fail(reason);
    // Decoded base64 offsets map to about 4/3 as many characters.
    const uint64_t at = mode_ == Mode::appended_raw ? base_ + local : base_ + local / 3 * 4;
    throw ParseError(file_.name, Position::byte_offset, at, label_ + ": " + reason);
  }

  Payload unpack(Bytes data, std::vector<std::byte> decoded, uint64_t needed, uint64_t count, ScalarType type) {
    const std::string what = std::to_string(count) + " values of " + std::to_string(scalar_size(type)) + " bytes";
    if (file_.compressor == VtpFile::Compressor::unsupported)
      fail("unsupported compressor '" + file_.compressor_name + "'");
    Payload p;
    if (file_.compressor == VtpFile::Compressor::zlib) {
      std::size_t consumed = 0;
      try {
        p.owned = inflate_blocks(data, file_.header64, file_.big_endian, needed, consumed);
      } catch (const ZlibBlockError& e) {
        fail_local(e.offset, std::string(e.what()) + " (" + what + ")");
      }
      p.view = p.owned;
      return p;
    }
    const std::size_t w = file_.header64 ? 8 : 4;
    if (data.size() < w) fail_local(0, "truncated: no room for the " + std::to_string(w) + "-byte size header");
    const uint64_t n =
        file_.header64 ? load<uint64_t>(data.data(), file_.big_endian) : load<uint32_t>(data.data(), file_.big_endian);
    if (n != needed) fail_local(0, "header says " + std::to_string(n) + " bytes, expected " + what);
    if (n > data.size() - w)
      fail_local(
          0, "truncated: " + std::to_string(n) + " bytes declared, " + std::to_string(data.size() - w) + " present");
    if (decoded.empty()) {
      p.view = data.subspan(w, static_cast<std::size_t>(n));
    } else {
      p.owned = std::move(decoded);
      p.view = Bytes(p.owned).subspan(w, static_cast<std::size_t>(n));
    }
    return p;
  }

  const VtpFile& file_;
  const tinyxml2::XMLElement& el_;
  const std::string& label_;
  Mode mode_ = Mode::inline_text;
  uint64_t base_ = 0;
};

}  // namespace

ArrayData open_array(const VtpFile& file, const tinyxml2::XMLElement& el, uint64_t count, const std::string& label,
                     bool integer_only) {
  ArrayData a;
  a.type_ = array_type(file, el, label);
  a.count_ = count;
  a.big_endian_ = file.big_endian;
  ArrayReader reader(file, el, label);
  if (integer_only && !is_integer(a.type_))
    reader.fail("must have an integer type, not " + std::string(el.Attribute("type")));
  const char* format = el.Attribute("format");
  if (format != nullptr && std::string_view(format) == "ascii") {
    a.ascii_ = true;
    reader.ascii(a.type_, count, a.ascii_reals_, a.ascii_integers_);
    return a;
  }
  Payload p = reader.binary(a.type_, count);
  a.owned_ = std::move(p.owned);
  a.view_ = p.view;
  return a;
}

std::vector<double> decode_reals(const VtpFile& file, const tinyxml2::XMLElement& el, uint64_t count,
                                 const std::string& label) {
  const ArrayData a = open_array(file, el, count, label, false);
  std::vector<double> out(a.size());
  a.to_reals(out.data());
  return out;
}

std::vector<int64_t> decode_integers(const VtpFile& file, const tinyxml2::XMLElement& el, uint64_t count,
                                     const std::string& label) {
  const ArrayData a = open_array(file, el, count, label, true);
  std::vector<int64_t> out(a.size());
  a.to_integers(out.data());
  return out;
}

}  // namespace msk::io::meshio
