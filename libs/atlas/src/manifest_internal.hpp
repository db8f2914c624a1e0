#pragma once
// The manifest message behind the public manifest API, shared by the resolver and exporter.
#include "msk/atlas.pb.h"

#include <string>

namespace msk::atlas::detail {

/// Parses manifest text. \throws io::ParseError naming `name` and the 1-based line.
msk::atlas::Manifest parse_manifest(const std::string& text, const std::string& name);

/// The text form of a manifest message.
std::string print_manifest(const msk::atlas::Manifest& manifest);

}  // namespace msk::atlas::detail
