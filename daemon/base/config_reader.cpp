#include "daemon/base/config_reader.hpp"

#include <cmath>
#include <sstream>

namespace mwd::daemon {

namespace {
std::string line_of(const toml::node& n) {
  const auto& src = n.source();
  return src.begin.line ? std::to_string(src.begin.line) : "?";
}
std::string dotted(std::string_view table, std::string_view key) { return std::string(table) + "." + std::string(key); }
}  // namespace

ConfigReader ConfigReader::from_file(const std::string& path) {
  try {
    return ConfigReader(toml::parse_file(path), path);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << path << ":" << e.source().begin.line << ": " << e.description();
    throw ConfigError(m.str());
  }
}

ConfigReader ConfigReader::from_string(std::string_view text, const std::string& name) {
  try {
    return ConfigReader(toml::parse(text, name), name);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << name << ":" << e.source().begin.line << ": " << e.description();
    throw ConfigError(m.str());
  }
}

std::string ConfigReader::where(std::string_view table, std::string_view key) const {
  const toml::node* t = root_.get(table);
  const toml::node* n = t && t->is_table() ? t->as_table()->get(key) : nullptr;
  return name_ + ":" + (n ? line_of(*n) : (t ? line_of(*t) : std::string("?"))) + ": " + dotted(table, key);
}

void ConfigReader::fail(std::string_view table, std::string_view key, const std::string& reason) const {
  throw ConfigError(where(table, key) + ": " + reason);
}

bool ConfigReader::has_table(std::string_view table) const {
  const toml::node* t = root_.get(table);
  return t && t->is_table();
}

bool ConfigReader::has(std::string_view table, std::string_view key) const {
  const toml::node* t = root_.get(table);
  return t && t->is_table() && t->as_table()->get(key) != nullptr;
}

const toml::node* ConfigReader::find(std::string_view table, std::string_view key) {
  used_.insert(dotted(table, key));
  const toml::node* t = root_.get(table);
  if (!t) return nullptr;
  if (!t->is_table()) throw ConfigError(name_ + ":" + line_of(*t) + ": " + std::string(table) + " must be a table");
  return t->as_table()->get(key);
}

toml::table& ConfigReader::resolved_table(std::string_view table) {
  if (toml::table* t = resolved_[table].as_table()) return *t;
  resolved_.insert_or_assign(table, toml::table{});
  return *resolved_[table].as_table();
}

void ConfigReader::set_resolved(std::string_view table, std::string_view key, std::string value) {
  resolved_table(table).insert_or_assign(key, std::move(value));
}

std::string ConfigReader::resolved_toml() const {
  std::ostringstream out;
  out << toml::toml_formatter(resolved_,
                              toml::toml_formatter::default_flags & ~toml::format_flags::allow_literal_strings);
  out << '\n';
  return out.str();
}

double ConfigReader::number(std::string_view table, std::string_view key, double fallback, double min, double max) {
  double v = fallback;
  optional_number(table, key, min, max, v);
  resolved_table(table).insert_or_assign(key, v);
  return v;
}

bool ConfigReader::optional_number(std::string_view table, std::string_view key, double min, double max, double& out) {
  const toml::node* n = find(table, key);
  if (!n) return false;
  double v;
  if (const auto f = n->value_exact<double>())
    v = *f;
  else if (const auto i = n->value_exact<std::int64_t>())
    v = static_cast<double>(*i);
  else
    fail(table, key, "must be a number");
  if (!std::isfinite(v) || v < min || v > max) {
    std::ostringstream m;
    m << "must be between " << min << " and " << max << ", got " << v;
    fail(table, key, m.str());
  }
  out = v;
  resolved_table(table).insert_or_assign(key, v);
  return true;
}

std::int64_t ConfigReader::integer(std::string_view table, std::string_view key, std::int64_t fallback,
                                   std::int64_t min, std::int64_t max) {
  const toml::node* n = find(table, key);
  std::int64_t v = fallback;
  if (n) {
    const auto i = n->value_exact<std::int64_t>();
    if (!i) fail(table, key, "must be a whole number");
    if (*i < min || *i > max)
      fail(table, key,
           "must be between " + std::to_string(min) + " and " + std::to_string(max) + ", got " + std::to_string(*i));
    v = *i;
  }
  resolved_table(table).insert_or_assign(key, v);
  return v;
}

bool ConfigReader::boolean(std::string_view table, std::string_view key, bool fallback) {
  const toml::node* n = find(table, key);
  bool v = fallback;
  if (n) {
    const auto b = n->value_exact<bool>();
    if (!b) fail(table, key, "must be true or false");
    v = *b;
  }
  resolved_table(table).insert_or_assign(key, v);
  return v;
}

std::string ConfigReader::string(std::string_view table, std::string_view key, std::string fallback) {
  const toml::node* n = find(table, key);
  std::string v = std::move(fallback);
  if (n) {
    const auto s = n->value_exact<std::string>();
    if (!s) fail(table, key, "must be a string");
    v = *s;
  }
  resolved_table(table).insert_or_assign(key, v);
  return v;
}

std::array<double, 3> ConfigReader::vector3(std::string_view table, std::string_view key,
                                            std::array<double, 3> fallback) {
  const toml::node* n = find(table, key);
  if (!n) {
    resolved_table(table).insert_or_assign(key, toml::array{fallback[0], fallback[1], fallback[2]});
    return fallback;
  }
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) fail(table, key, "must be an array of three numbers");
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::node& e = *a->get(i);
    if (const auto f = e.value_exact<double>())
      out[i] = *f;
    else if (const auto k = e.value_exact<std::int64_t>())
      out[i] = static_cast<double>(*k);
    else
      fail(table, key, "must be an array of three numbers");
    if (!std::isfinite(out[i])) fail(table, key, "must hold finite numbers");
  }
  resolved_table(table).insert_or_assign(key, toml::array{out[0], out[1], out[2]});
  return out;
}

std::array<std::string, 3> ConfigReader::strings3(std::string_view table, std::string_view key,
                                                  std::array<std::string, 3> fallback) {
  const toml::node* n = find(table, key);
  if (!n) {
    resolved_table(table).insert_or_assign(key, toml::array{fallback[0], fallback[1], fallback[2]});
    return fallback;
  }
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) fail(table, key, "must be an array of three strings");
  std::array<std::string, 3> out;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto s = a->get(i)->value_exact<std::string>();
    if (!s) fail(table, key, "must be an array of three strings");
    out[i] = *s;
  }
  resolved_table(table).insert_or_assign(key, toml::array{out[0], out[1], out[2]});
  return out;
}

std::optional<std::vector<std::string>> ConfigReader::string_list(std::string_view table, std::string_view key) {
  const toml::node* n = find(table, key);
  if (!n) return std::nullopt;
  const toml::array* a = n->as_array();
  if (!a) fail(table, key, "must be an array of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto s = a->get(i)->value_exact<std::string>();
    if (!s) fail(table, key, "must be an array of strings");
    out.push_back(*s);
  }
  toml::array resolved;
  for (const auto& s : out) resolved.push_back(s);
  resolved_table(table).insert_or_assign(key, std::move(resolved));
  return out;
}

void ConfigReader::finish() const {
  for (const auto& [tkey, tnode] : root_) {
    const std::string table(tkey.str());
    if (!tnode.is_table()) {
      throw ConfigError(name_ + ":" + line_of(tnode) + ": " + table + ": unknown key (settings belong in a [table])");
    }
    bool table_known = false;
    for (const auto& u : used_)
      if (u.compare(0, table.size() + 1, table + ".") == 0) table_known = true;
    if (!table_known) throw ConfigError(name_ + ":" + line_of(tnode) + ": [" + table + "]: unknown table");
    for (const auto& [k, v] : *tnode.as_table()) {
      const std::string full = table + "." + std::string(k.str());
      if (!used_.count(full)) throw ConfigError(name_ + ":" + line_of(v) + ": " + full + ": unknown key");
    }
  }
}

}  // namespace mwd::daemon
