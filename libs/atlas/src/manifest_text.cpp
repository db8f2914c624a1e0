#include <atlas/manifest.hpp>
#include <io/error.hpp>

#include "manifest_internal.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <fstream>
#include <optional>
#include <sstream>

namespace msk::atlas {
namespace detail {
namespace {

// Keeps protobuf's first error with its line so it can become a ParseError.
class FirstError : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column, const std::string& message) override {
    if (!line_) {
      line_ = line + 1;  // protobuf counts lines from 0
      message_ = "column " + std::to_string(column + 1) + ": " + message;
    }
  }
  int line() const { return line_.value_or(0); }
  const std::string& message() const { return message_; }

 private:
  std::optional<int> line_;
  std::string message_;
};

}  // namespace

msk::atlas::Manifest parse_manifest(const std::string& text, const std::string& name) {
  msk::atlas::Manifest manifest;
  google::protobuf::TextFormat::Parser parser;
  FirstError errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, &manifest))
    throw io::ParseError(name, io::Position::line, static_cast<uint64_t>(errors.line()),
                         "not a msk.atlas.Manifest: " + errors.message());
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
