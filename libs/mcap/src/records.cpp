// The small out-of-line parts of records.hpp and errors.hpp.
#include <mcap/errors.hpp>
#include <mcap/records.hpp>

#include "codec.hpp"

namespace mcap {

FormatError::FormatError(const std::string& file, uint64_t offset, const std::string& reason)
    : std::runtime_error((file.empty() ? std::string() : file + ": ") + "byte " + std::to_string(offset) + ": " +
                         reason),
      offset_(offset) {}

const char* compression_name(Compression c) noexcept {
  switch (c) {
    case Compression::none:
      return "";
    case Compression::lz4:
      return "lz4";
    case Compression::zstd:
      return "zstd";
  }
  return "";
}

Compression compression_from_name(const std::string& name) {
  try {
    return detail::compression_named(name);
  } catch (const detail::Malformed& e) {
    throw FormatError("", 0, e.what());
  }
}

}  // namespace mcap
