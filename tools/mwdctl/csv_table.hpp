// A small CSV reader for mwdctl's offline commands: a header line, then
// rows of comma-separated fields. Blank lines and lines starting with '#'
// are comments. Errors name the file, line and column.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mwd::tools {

class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CsvTable {
 public:
  // Throws CsvError when the file cannot be read or a row has the wrong number of fields.
  static CsvTable read_file(const std::string& path);
  static CsvTable parse(std::string_view text, std::string source_name);

  bool has_column(std::string_view name) const noexcept { return index_of(name).has_value(); }
  std::size_t rows() const noexcept { return cells_.size(); }

  // The number in a column of a row; throws CsvError naming line and column
  // when the column is missing or the field is not a finite number.
  double number(std::size_t row, std::string_view column) const;
  const std::string& text(std::size_t row, std::string_view column) const;
  std::size_t line_of(std::size_t row) const noexcept { return lines_[row]; }
  const std::string& source() const noexcept { return source_; }
  const std::vector<std::string>& header() const noexcept { return header_; }

 private:
  std::optional<std::size_t> index_of(std::string_view name) const noexcept;
  std::size_t require(std::string_view name) const;

  std::string source_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> cells_;
  std::vector<std::size_t> lines_;
};

}  // namespace mwd::tools
