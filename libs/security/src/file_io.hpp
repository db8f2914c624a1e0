#pragma once
/// \file Whole-file reads and atomic writes with an exact mode, for keys, certificates and
/// signed documents. Private to msk_security.
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace msk::security::detail {

/// The bytes of \p file. Throws SecurityError(file, "cannot read: <reason>").
std::string read_file(const std::filesystem::path& file);

/// Writes \p content to "<file>.tmp", created with \p mode from the start (and fchmod'ed to it
/// in case it existed), flushes it to disk and renames it over \p file, so \p file is never
/// half-written nor, even briefly, more permissive than \p mode. Throws SecurityError(file, ...).
void write_file_atomically(const std::filesystem::path& file, std::string_view content, mode_t mode);

}  // namespace msk::security::detail
