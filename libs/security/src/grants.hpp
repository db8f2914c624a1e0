#pragma once
/// \file The grants of a DDS Security permissions document (tinyxml2). Private to msk_security.
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace msk::security::detail {

/// One <grant> of <dds><permissions>: its name, subject_name and validity (nullopt when the
/// element is missing or its times are malformed; the text is kept for the message).
struct Grant {
  std::string name;
  std::string subject_name;
  std::string not_before_text, not_after_text;
  std::optional<std::chrono::system_clock::time_point> not_before, not_after;
};

/// The grants of the permissions document \p xml. Throws SecurityError(file, ...) when it is not
/// well-formed XML or has no <dds><permissions>.
std::vector<Grant> read_grants(const std::string& xml, const std::filesystem::path& file);

/// Throws SecurityError(file, ...) unless \p xml is well-formed XML whose root is <dds>.
/// \p what names the document ("governance document").
void check_dds_xml(const std::string& xml, const std::filesystem::path& file, const std::string& what);

}  // namespace msk::security::detail
