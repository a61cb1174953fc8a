// Typed, validated access to a TOML document: every value is checked for
// type and range, every key that is read is remembered, and finish() refuses
// the keys nobody read. Errors name the file, line, key and reason.
#pragma once

#include <toml++/toml.h>
#include <array>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mwd::daemon {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigReader {
 public:
  // Throws ConfigError for an unreadable file or a TOML syntax error.
  static ConfigReader from_file(const std::string& path);
  static ConfigReader from_string(std::string_view text, const std::string& name);

  bool has_table(std::string_view table) const;
  bool has(std::string_view table, std::string_view key) const;  // the file gives this key
  double number(std::string_view table, std::string_view key, double fallback, double min, double max);
  std::int64_t integer(std::string_view table, std::string_view key, std::int64_t fallback, std::int64_t min,
                       std::int64_t max);
  bool boolean(std::string_view table, std::string_view key, bool fallback);
  std::string string(std::string_view table, std::string_view key, std::string fallback);
  // Optional number: returns false (and leaves out alone) when the key is absent.
  bool optional_number(std::string_view table, std::string_view key, double min, double max, double& out);
  std::array<double, 3> vector3(std::string_view table, std::string_view key, std::array<double, 3> fallback);
  std::array<std::string, 3> strings3(std::string_view table, std::string_view key,
                                      std::array<std::string, 3> fallback);
  // An array of strings of any length; nullopt when the key is absent.
  std::optional<std::vector<std::string>> string_list(std::string_view table, std::string_view key);

  // A key's line, for messages about values that are valid alone but not together.
  std::string where(std::string_view table, std::string_view key) const;
  [[noreturn]] void fail(std::string_view table, std::string_view key, const std::string& reason) const;

  // Every value read, as the program will use it: the file's value or the
  // default, as TOML that reads back to the same configuration (every key
  // explicit). A recording keeps it, so a replay needs no other file.
  std::string resolved_toml() const;
  // Records a value resolved outside the reader (the WMM date of "today").
  void set_resolved(std::string_view table, std::string_view key, std::string value);

  // Refuses unknown tables and keys (call after reading everything).
  void finish() const;
  const std::string& name() const noexcept { return name_; }

 private:
  ConfigReader(toml::table root, std::string name) : root_(std::move(root)), name_(std::move(name)) {}
  const toml::node* find(std::string_view table, std::string_view key);
  toml::table& resolved_table(std::string_view table);

  toml::table root_;
  std::string name_;
  std::set<std::string, std::less<>> used_;  // "table.key"
  toml::table resolved_;
};

}  // namespace mwd::daemon
