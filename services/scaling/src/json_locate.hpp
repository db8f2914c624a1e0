#pragma once
/// \file Finding where a value sits in a JSON text. nlohmann::json keeps no source positions, so
/// an error about the structure of a well-formed document (a missing field, a wrong type) would
/// otherwise have no byte offset to report. Internal to msk::scaling.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace msk::scaling::json_locate {

/// One step of a path into a JSON document: an object member name or an array index.
using Step = std::variant<std::string, size_t>;
using Path = std::vector<Step>;

/// The 0-based byte offset of the value at `path` in `text`, which must be well-formed JSON (as
/// already checked by a parser). When the path leaves the document (a missing member, an index
/// past the end), the offset of the deepest value on the path that exists. Member names are
/// compared as written, without decoding escapes.
uint64_t offset_of(std::string_view text, const Path& path);

/// `path` as a JSON pointer ("/markups/0/controlPoints/2/position"), for messages.
std::string pointer(const Path& path);

}  // namespace msk::scaling::json_locate
