#include "daemon/config_reader.hpp"

#include <cmath>
#include <sstream>

namespace mwd::daemon {

namespace {
std::string line_of(const toml::node& n) {
  const auto& src = n.source();
  return src.begin.line ? std::to_string(src.begin.line) : "?";
}
std::string dotted(std::string_view table, std::string_view key) {
  return std::string(table) + "." + std::string(key);
}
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

ConfigReader ConfigReader::from_string(std::string_view text, std::string name) {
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

const toml::node* ConfigReader::find(std::string_view table, std::string_view key) {
  used_.insert(dotted(table, key));
  const toml::node* t = root_.get(table);
  if (!t) return nullptr;
  if (!t->is_table()) throw ConfigError(name_ + ":" + line_of(*t) + ": " + std::string(table) + " must be a table");
  return t->as_table()->get(key);
}

double ConfigReader::number(std::string_view table, std::string_view key, double fallback, double min, double max) {
  double v = fallback;
  optional_number(table, key, min, max, v);
  return v;
}

bool ConfigReader::optional_number(std::string_view table, std::string_view key, double min, double max,
                                   double& out) {
  const toml::node* n = find(table, key);
  if (!n) return false;
  double v;
  if (const auto f = n->value_exact<double>()) v = *f;
  else if (const auto i = n->value_exact<std::int64_t>()) v = static_cast<double>(*i);
  else fail(table, key, "must be a number");
  if (!std::isfinite(v) || v < min || v > max) {
    std::ostringstream m;
    m << "must be between " << min << " and " << max << ", got " << v;
    fail(table, key, m.str());
  }
  out = v;
  return true;
}

std::int64_t ConfigReader::integer(std::string_view table, std::string_view key, std::int64_t fallback,
                                   std::int64_t min, std::int64_t max) {
  const toml::node* n = find(table, key);
  if (!n) return fallback;
  const auto i = n->value_exact<std::int64_t>();
  if (!i) fail(table, key, "must be a whole number");
  if (*i < min || *i > max)
    fail(table, key, "must be between " + std::to_string(min) + " and " + std::to_string(max) + ", got " +
                         std::to_string(*i));
  return *i;
}

bool ConfigReader::boolean(std::string_view table, std::string_view key, bool fallback) {
  const toml::node* n = find(table, key);
  if (!n) return fallback;
  const auto b = n->value_exact<bool>();
  if (!b) fail(table, key, "must be true or false");
  return *b;
}

std::string ConfigReader::string(std::string_view table, std::string_view key, std::string fallback) {
  const toml::node* n = find(table, key);
  if (!n) return fallback;
  const auto s = n->value_exact<std::string>();
  if (!s) fail(table, key, "must be a string");
  return *s;
}

std::array<double, 3> ConfigReader::vector3(std::string_view table, std::string_view key,
                                            std::array<double, 3> fallback) {
  const toml::node* n = find(table, key);
  if (!n) return fallback;
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) fail(table, key, "must be an array of three numbers");
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::node& e = *a->get(i);
    if (const auto f = e.value_exact<double>()) out[i] = *f;
    else if (const auto k = e.value_exact<std::int64_t>()) out[i] = static_cast<double>(*k);
    else fail(table, key, "must be an array of three numbers");
    if (!std::isfinite(out[i])) fail(table, key, "must hold finite numbers");
  }
  return out;
}

std::array<std::string, 3> ConfigReader::strings3(std::string_view table, std::string_view key,
                                                  std::array<std::string, 3> fallback) {
  const toml::node* n = find(table, key);
  if (!n) return fallback;
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) fail(table, key, "must be an array of three strings");
  std::array<std::string, 3> out;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto s = a->get(i)->value_exact<std::string>();
    if (!s) fail(table, key, "must be an array of three strings");
    out[i] = *s;
  }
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
  return out;
}

void ConfigReader::finish() const {
  for (const auto& [tkey, tnode] : root_) {
    const std::string table(tkey.str());
    if (!tnode.is_table()) {
      throw ConfigError(name_ + ":" + line_of(tnode) + ": " + table +
                        ": unknown key (settings belong in a [table])");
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
