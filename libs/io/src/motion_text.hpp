#pragma once
/// \file Private text helpers of the motion readers (TRC, MOT/STO): line iteration with
/// 1-based line numbers, cell splitting and strict number parsing.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace msk::io::motion_detail {

/// Reads a whole file into memory. Throws IoError naming the file when it cannot be read.
std::string read_whole_file(const std::filesystem::path& path);

/// Iterates over the lines of a text, accepting LF, CRLF and lone CR endings.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}
  /// Sets `line` to the next line without its ending; false at the end of the text.
  bool next(std::string_view& line);
  /// 1-based number of the line last returned by next() (0 before the first call).
  uint64_t line_number() const noexcept { return line_number_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  uint64_t line_number_ = 0;
};

/// Strips spaces, tabs and other ASCII whitespace from both ends.
std::string_view trim(std::string_view s);
/// True when the line holds nothing but whitespace.
bool is_blank(std::string_view s);
/// Splits on every tab (empty cells kept; a line without tabs is one cell).
std::vector<std::string_view> split_tabs(std::string_view s);
/// Splits on runs of spaces and tabs (no empty cells).
std::vector<std::string_view> split_whitespace(std::string_view s);
/// Cells of a row: tab-separated when the line holds a tab, whitespace-separated otherwise;
/// each cell trimmed; trailing empty cells (trailing tabs) dropped.
std::vector<std::string_view> split_cells(std::string_view s);

/// Parses a whole cell as a decimal floating-point number (a leading '+' is accepted,
/// "nan"/"inf" as from_chars spells them). nullopt when the cell is not exactly a number.
std::optional<double> parse_double(std::string_view cell);
/// Parses a whole cell as a decimal integer; nullopt otherwise.
std::optional<int64_t> parse_int(std::string_view cell);
/// ASCII lower-case copy.
std::string to_lower(std::string_view s);
/// Shortest decimal text that reads back as exactly `v` (std::to_chars).
std::string format_shortest(double v);
/// Length units per metre (exact divisors: mm 1000, cm 100, dm 10, m 1), case-insensitive,
/// blanks ignored; nullopt for an unknown unit. Dividing by these keeps mm values exact.
std::optional<double> units_per_metre(std::string_view units);
/// Quotes a cell for an error message, cut to 40 characters.
std::string quote_cell(std::string_view cell);

}  // namespace msk::io::motion_detail
