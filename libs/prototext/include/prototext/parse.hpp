#pragma once
/// \file Protobuf text format read into a message, with the first error and its line.
#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <optional>
#include <string>

namespace msk::prototext {

/// The first error protobuf's text parser reported.
struct TextError {
  int line = 0;         ///< 1-based
  std::string message;  ///< "column C: what"
};

/// Parses `text` into `message`; with `locations`, records where each field was. Returns the
/// first error when the text is not a valid `message` (syntax, unknown field, bad value).
std::optional<TextError> parse(const std::string& text, google::protobuf::Message& message,
                               google::protobuf::TextFormat::ParseInfoTree* locations = nullptr);

}  // namespace msk::prototext
