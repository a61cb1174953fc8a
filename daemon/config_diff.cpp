#include "daemon/config_diff.hpp"

#include <charconv>
#include <map>
#include <sstream>

#include <toml++/toml.h>

#include "daemon/base/config_reader.hpp"

namespace mwd::daemon {

namespace {

std::map<std::string, std::string> flatten(std::string_view text, const char* name) {
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(name));
  } catch (const toml::parse_error& e) {
    throw ConfigError(std::string(name) + ": " + std::string(e.description()));
  }
  std::map<std::string, std::string> out;
  for (const auto& [tk, tn] : root) {
    const toml::table* t = tn.as_table();
    if (!t) continue;
    for (const auto& [k, v] : *t) {
      std::ostringstream value;
      if (const auto* a = v.as_array())
        value << *a;
      else if (const auto* s = v.as_string())
        value << '"' << s->get() << '"';
      else if (const auto* f = v.as_floating_point()) {
        char buf[32];  // the shortest text that reads back to the same double
        const auto r = std::to_chars(buf, buf + sizeof buf, f->get());
        value << std::string_view(buf, static_cast<std::size_t>(r.ptr - buf));
      } else if (const auto* i = v.as_integer())
        value << i->get();
      else if (const auto* b = v.as_boolean())
        value << (b->get() ? "true" : "false");
      else
        value << "(a " << v.type() << ")";
      out[std::string(tk.str()) + "." + std::string(k.str())] = value.str();
    }
  }
  return out;
}

}  // namespace

std::vector<ConfigDifference> config_differences(std::string_view recorded_toml, std::string_view now_toml) {
  const auto a = flatten(recorded_toml, "the recorded configuration");
  const auto b = flatten(now_toml, "the replay configuration");
  std::vector<ConfigDifference> out;
  for (const auto& [k, v] : a) {
    const auto it = b.find(k);
    if (it == b.end())
      out.push_back({k, v, "(absent)"});
    else if (it->second != v)
      out.push_back({k, v, it->second});
  }
  for (const auto& [k, v] : b)
    if (!a.count(k)) out.push_back({k, "(absent)", v});
  return out;
}

}  // namespace mwd::daemon
