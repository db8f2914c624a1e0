#pragma once
// Writing a whole file in one place, so every writer reports failures the same way.
#include <cstddef>
#include <filesystem>
#include <span>

namespace msk::io::detail {

/// Replaces `path` with `bytes`. \throws IoError naming the file when it cannot be opened or
/// the write fails (e.g. disk full).
void write_file(const std::filesystem::path& path, std::span<const char> bytes);

}  // namespace msk::io::detail
