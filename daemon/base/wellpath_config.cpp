#include "daemon/base/wellpath_config.hpp"

#include <array>

#include "daemon/base/small_file.hpp"

namespace mwd::daemon {

namespace {

using survey_log::LengthUnit;
using survey_log::NorthReference;
using survey_log::WellpathSettings;

constexpr std::string_view kTable = "wellpath";
constexpr double kMaxLength = kMaxWellpathLength;
constexpr std::size_t kMaxWellpathFileBytes = 1 << 20;  // the file may be mwd-web's whole configuration
constexpr std::array<std::string_view, 9> kKeys{
    "tie_in_md",          "tie_in_tvd",     "tie_in_north", "tie_in_east", "tie_in_inclination_deg",
    "tie_in_azimuth_deg", "vs_azimuth_deg", "units",        "north"};

std::string known_keys() {
  std::string s;
  for (std::string_view k : kKeys) s += (s.empty() ? "" : ", ") + std::string(k);
  return s;
}

}  // namespace

LengthUnit parse_length_unit(std::string_view v, bool& ok) {
  ok = v == "m" || v == "ft";
  return v == "ft" ? LengthUnit::foot : LengthUnit::metre;
}

NorthReference parse_north_reference(std::string_view v, bool& ok) {
  ok = v == "true" || v == "grid";
  return v == "grid" ? NorthReference::grid_north : NorthReference::true_north;
}

WellpathSettings read_wellpath_table(ConfigReader& r) {
  WellpathSettings w;
  w.tie_in.md = r.number(kTable, "tie_in_md", 0.0, -kMaxLength, kMaxLength);
  w.tie_in.tvd = r.number(kTable, "tie_in_tvd", 0.0, -kMaxLength, kMaxLength);
  w.tie_in.north = r.number(kTable, "tie_in_north", 0.0, -kMaxLength, kMaxLength);
  w.tie_in.east = r.number(kTable, "tie_in_east", 0.0, -kMaxLength, kMaxLength);
  w.tie_in.inclination_deg = r.number(kTable, "tie_in_inclination_deg", 0.0, 0.0, 180.0);
  w.tie_in.azimuth_deg = r.number(kTable, "tie_in_azimuth_deg", 0.0, 0.0, 360.0);
  w.vs_azimuth_deg = r.number(kTable, "vs_azimuth_deg", 0.0, 0.0, 360.0);
  bool ok = true;
  const std::string units = r.string(kTable, "units", "m");
  w.units = parse_length_unit(units, ok);
  if (!ok) r.fail(kTable, "units", "must be \"m\" or \"ft\", got \"" + units + "\"");
  const std::string north = r.string(kTable, "north", "true");
  w.north = parse_north_reference(north, ok);
  if (!ok) r.fail(kTable, "north", "must be \"true\" or \"grid\", got \"" + north + "\"");
  return w;
}

WellpathSettings read_wellpath_file(const std::string& path) {
  SmallFileOptions small;
  small.max_bytes = kMaxWellpathFileBytes;
  const SmallFile file = read_small_file(path, small);
  if (!file.ok()) throw ConfigError(file.error);
  const std::string& text = file.bytes;
  ConfigReader r = ConfigReader::from_string(text, path);  // syntax errors, with their line
  // The file may be mwd-web's whole configuration: only [wellpath] is ours to
  // check, so its keys are checked here rather than by r.finish().
  const toml::table root = toml::parse(text, path);
  const toml::node* table = root.get(kTable);
  if (!table) throw ConfigError(path + ": no [wellpath] table (its keys: " + known_keys() + ")");
  if (!table->is_table()) throw ConfigError(path + ": wellpath must be a table ([wellpath])");
  for (const auto& [key, value] : *table->as_table()) {
    bool known = false;
    for (std::string_view k : kKeys) known = known || key.str() == k;
    if (!known) r.fail(kTable, key.str(), "unknown key (the [wellpath] keys are " + known_keys() + ")");
  }
  return read_wellpath_table(r);
}

}  // namespace mwd::daemon
