#pragma once
// A tokenizer over text formats (OBJ, OFF, PLY's ascii body and header, ASCII STL, VTP ascii
// arrays) that tracks line numbers so that every error names its line.
#include <io/error.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace msk::io::meshio {

class TextCursor {
 public:
  /// `first_line` is the number of the line `text` starts on; `comment` (0: none) starts a
  /// comment running to the end of its line.
  TextCursor(std::string_view text, std::string file, uint64_t first_line = 1, char comment = 0)
      : text_(text), file_(std::move(file)), line_(first_line), token_line_(first_line), comment_(comment) {}

  /// The next token, crossing line ends and comments; empty at the end of the text.
  std::string_view token();
  /// The next token of the current line; empty when the line (or the text) ends.
  std::string_view token_on_line();
  /// Skips the rest of the current line and its line end.
  void end_line();
  /// Whether only whitespace and comments remain.
  bool at_end();

  /// Line of the last token returned (1-based).
  uint64_t token_line() const noexcept { return token_line_; }
  /// Line the cursor is on.
  uint64_t line() const noexcept { return line_; }
  std::size_t pos() const noexcept { return pos_; }
  std::size_t remaining() const noexcept { return text_.size() - pos_; }
  const std::string& file() const noexcept { return file_; }

  /// ParseError at the line of the last token.
  [[noreturn]] void fail(const std::string& reason) const;

  /// `tok` as a number (a leading '+' is accepted; nan and inf parse; trailing characters
  /// fail). `what` names the value in the error.
  double to_real(std::string_view tok, std::string_view what) const;
  /// Like to_real, and fails for a non-finite value.
  double to_finite(std::string_view tok, std::string_view what) const;
  int64_t to_integer(std::string_view tok, std::string_view what) const;

  /// The next token (token()) as a number; fails at the end of the text.
  double next_real(std::string_view what) { return to_real(expect(what), what); }
  double next_finite(std::string_view what) { return to_finite(expect(what), what); }
  int64_t next_integer(std::string_view what) { return to_integer(expect(what), what); }
  /// The next token, failing with "unexpected end of file, expected <what>" when none is left.
  std::string_view expect(std::string_view what);

 private:
  void skip_blank_on_line();
  std::string_view take_token();

  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0;
  uint64_t line_;
  uint64_t token_line_;
  char comment_;
};

/// ASCII case-insensitive equality.
bool iequals(std::string_view a, std::string_view b);

/// Text escaped for an XML attribute value or element (&, <, >, ", ').
std::string escape_xml(const std::string& s);

}  // namespace msk::io::meshio
