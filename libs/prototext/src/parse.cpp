#include <prototext/parse.hpp>

#include <google/protobuf/io/tokenizer.h>

namespace msk::prototext {
namespace {

// Keeps protobuf's first error with its line.
class FirstError : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column, const std::string& message) override {
    if (error_) return;
    error_ = TextError{.line = line + 1,  // protobuf counts lines from 0
                       .message = "column " + std::to_string(column + 1) + ": " + message};
  }
  const std::optional<TextError>& error() const { return error_; }

 private:
  std::optional<TextError> error_;
};

}  // namespace

std::optional<TextError> parse(const std::string& text, google::protobuf::Message& message,
                               google::protobuf::TextFormat::ParseInfoTree* locations) {
  google::protobuf::TextFormat::Parser parser;
  FirstError errors;
  parser.RecordErrorsTo(&errors);
  if (locations) parser.WriteLocationsTo(locations);
  if (parser.ParseFromString(text, &message)) return std::nullopt;
  return errors.error().value_or(TextError{.message = "not valid text format"});
}

}  // namespace msk::prototext
