#include "tools/mwdctl/csv_table.hpp"

#include <charconv>
#include <cmath>

#include "daemon/base/small_file.hpp"

namespace mwd::tools {

namespace {

constexpr std::size_t kMaxCsvBytes = std::size_t{256} << 20;  // far more rows than a sweep's

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.emplace_back(trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

CsvTable CsvTable::read_file(const std::string& path) {
  daemon::SmallFileOptions o;
  o.max_bytes = kMaxCsvBytes;
  const daemon::SmallFile file = daemon::read_small_file(path, o);
  if (!file.ok()) throw CsvError(file.error);
  return parse(file.bytes, path);
}

CsvTable CsvTable::parse(std::string_view text, std::string source_name) {
  CsvTable t;
  t.source_ = std::move(source_name);
  std::size_t line_no = 0, pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == std::string_view::npos ? text.npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string_view body = trim(line);
    if (body.empty() || body.front() == '#') continue;
    auto fields = split(body);
    if (t.header_.empty()) {
      t.header_ = std::move(fields);
      for (std::size_t i = 0; i < t.header_.size(); ++i) {
        if (t.header_[i].empty())
          throw CsvError(t.source_ + ":" + std::to_string(line_no) + ": empty column name in header");
        for (std::size_t j = 0; j < i; ++j)
          if (t.header_[j] == t.header_[i])
            throw CsvError(t.source_ + ":" + std::to_string(line_no) + ": column '" + t.header_[i] +
                           "' appears twice in the header");
      }
      continue;
    }
    if (fields.size() != t.header_.size())
      throw CsvError(t.source_ + ":" + std::to_string(line_no) + ": expected " + std::to_string(t.header_.size()) +
                     " fields, found " + std::to_string(fields.size()));
    t.cells_.push_back(std::move(fields));
    t.lines_.push_back(line_no);
  }
  if (t.header_.empty()) throw CsvError(t.source_ + ": no header line");
  return t;
}

std::optional<std::size_t> CsvTable::index_of(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  return std::nullopt;
}

std::size_t CsvTable::require(std::string_view name) const {
  const auto i = index_of(name);
  if (!i) throw CsvError(source_ + ": missing column '" + std::string(name) + "'");
  return *i;
}

const std::string& CsvTable::text(std::size_t row, std::string_view column) const {
  return cells_.at(row)[require(column)];
}

double CsvTable::number(std::size_t row, std::string_view column) const {
  const std::string& s = text(row, column);
  double v = 0.0;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (!s.empty() && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (s.empty() || ec != std::errc{} || ptr != last || !std::isfinite(v))
    throw CsvError(source_ + ":" + std::to_string(lines_[row]) + ": column '" + std::string(column) + "': '" + s +
                   "' is not a finite number");
  return v;
}

}  // namespace mwd::tools
