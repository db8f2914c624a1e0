#include <io/error.hpp>

namespace msk::io {

ParseError::ParseError(std::string file, Position kind, uint64_t where, const std::string& reason)
    : std::runtime_error(file + ":" + (kind == Position::line ? "line " : "byte ") + std::to_string(where) + ": " +
                         reason),
      file_(std::move(file)),
      kind_(kind),
      where_(where) {}

}  // namespace msk::io
