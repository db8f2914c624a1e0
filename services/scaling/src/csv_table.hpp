#pragma once
/// \file A small CSV table reader shared by the landmark and marker-mapping readers: a header
/// line naming the columns, then one row per line. Internal to msk::scaling.
///
/// Tolerated: a UTF-8 byte order mark, CRLF endings, blank lines, `#` comment lines, spaces
/// around cells, double-quoted cells (with "" for a quote). Every error is an io::ParseError
/// naming the file and the 1-based line.
#include <scaling/patient_landmarks.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace msk::scaling::csv {

/// One data line: its cells (trimmed, unquoted) and where it was.
struct Row {
  uint64_t line = 0;
  std::vector<std::string> cells;
};

/// A CSV file read: the lower-cased header names and the data rows, each with exactly as many
/// cells as the header.
class Table {
 public:
  /// Reads `path`. `accepted` lists every column name the caller understands, `required` the
  /// ones that must be present; an unknown or repeated column is an error (a typo in an optional
  /// column name would otherwise be silently ignored).
  /// \throws io::IoError, io::ParseError.
  Table(const std::filesystem::path& path, const std::vector<std::string>& accepted,
        const std::vector<std::string>& required);

  const std::string& file() const noexcept { return file_; }
  const std::vector<Row>& rows() const noexcept { return rows_; }
  /// Index of column `name`, or nullopt when the file does not have it.
  std::optional<size_t> column(std::string_view name) const;

  /// The cell of `name` in `row`, or "" when the column is absent.
  std::string_view cell(const Row& row, std::string_view name) const;
  /// The cell parsed as a finite number; `fallback` when the column is absent or the cell empty
  /// (nullopt fallback: the value is required).
  double number(const Row& row, std::string_view name, std::optional<double> fallback = std::nullopt) const;
  /// The cell as a landmark kind (bony|derived|skin, any case); `fallback` when absent or empty.
  LandmarkKind kind(const Row& row, std::string_view name, LandmarkKind fallback) const;

  [[noreturn]] void fail(uint64_t line, const std::string& reason) const;

 private:
  std::string file_;
  std::vector<std::string> header_;
  std::vector<Row> rows_;
};

/// Reads a whole file into memory. \throws io::IoError naming the file.
std::string read_file(const std::filesystem::path& path);

}  // namespace msk::scaling::csv
