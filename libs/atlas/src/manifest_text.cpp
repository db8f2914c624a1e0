#include <atlas/manifest.hpp>
#include <io/error.hpp>

#include "manifest_internal.hpp"

#include <prototext/parse.hpp>

#include <google/protobuf/text_format.h>

#include <fstream>
#include <sstream>

namespace msk::atlas {
namespace detail {

msk::atlas::Manifest parse_manifest(const std::string& text, const std::string& name) {
  msk::atlas::Manifest manifest;
  if (const auto error = prototext::parse(text, manifest))
    throw io::ParseError(name, io::Position::line, static_cast<uint64_t>(error->line),
                         "not a msk.atlas.Manifest: " + error->message);
  return manifest;
}

std::string print_manifest(const msk::atlas::Manifest& manifest) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(manifest, &text);
  return text;
}

}  // namespace detail

std::string read_manifest_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::IoError("cannot read manifest '" + path.string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  (void)detail::parse_manifest(s.str(), path.string());
  return s.str();
}

void write_manifest_text(const std::filesystem::path& path, const std::string& text, const std::string& comment) {
  (void)detail::parse_manifest(text, path.string());
  std::ofstream out(path, std::ios::binary);
  out << "# proto-file: proto/msk/atlas.proto\n# proto-message: msk.atlas.Manifest\n";
  if (!comment.empty()) out << "# " << comment << "\n";
  out << text;
  if (!out) throw io::IoError("cannot write '" + path.string() + "'");
}

std::string canonical_manifest_text(const std::string& text, const std::string& name) {
  return detail::print_manifest(detail::parse_manifest(text, name));
}

}  // namespace msk::atlas
