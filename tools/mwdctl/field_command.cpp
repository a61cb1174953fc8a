#include "tools/mwdctl/field_command.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <utility>

#include "daemon/base/small_file.hpp"
#include "geo/wmm2025_embedded.hpp"
#include "tools/cli/cli_args.hpp"

namespace mwd::tools {

namespace {

// A WMM.COF is about 20 kB.
constexpr std::size_t kMaxCoefficientFileBytes = 1 << 20;

std::string read_file(const std::string& path) {
  daemon::SmallFileOptions o;
  o.max_bytes = kMaxCoefficientFileBytes;
  daemon::SmallFile file = daemon::read_small_file(path, o);
  if (!file.ok()) throw std::runtime_error("the coefficient file: " + file.error);
  return std::move(file.bytes);
}

std::string zone_label(const geo::UtmZone& zone) {
  return std::to_string(zone.number) + (zone.hemisphere == geo::Hemisphere::north ? "N" : "S");
}

}  // namespace

FieldReport compute_field_report(const FieldOptions& opt, double decimal_year) {
  FieldReport report;
  report.model = opt.model_path.empty() ? parse_wmm_coefficients(geo::wmm2025_cof_text())
                                        : parse_wmm_coefficients(read_file(opt.model_path));
  report.field =
      evaluate_geomagnetic_field(report.model, {opt.latitude_deg, opt.longitude_deg, opt.height_km}, decimal_year);
  if (opt.utm_zone)
    report.grid_convergence_deg = geo::utm_grid_convergence_deg(opt.latitude_deg, opt.longitude_deg, *opt.utm_zone);
  return report;
}

void print_field_text(std::ostream& out, const FieldReport& r, const FieldOptions& opt) {
  const GeomagneticField& f = r.field;
  char line[160];
  std::snprintf(line, sizeof line, "%s at lat %.6f, lon %.6f, height %.3f km, date %.4f\n", r.model.name.c_str(),
                opt.latitude_deg, opt.longitude_deg, opt.height_km, f.decimal_year);
  out << line;
  auto row = [&](const char* label, double value, const char* unit) {
    std::snprintf(line, sizeof line, "  %-18s %12.*f %s\n", label, unit[0] == 'n' ? 1 : 3, value, unit);
    out << line;
  };
  row("total field F", f.total_nt, "nT");
  row("dip I", f.inclination_deg, "deg");
  row("declination D", f.declination_deg, "deg");
  row("horizontal H", f.horizontal_nt, "nT");
  row("north X", f.north_nt, "nT");
  row("east Y", f.east_nt, "nT");
  row("down Z", f.down_nt, "nT");
  if (r.grid_convergence_deg) {
    const std::string label = "grid conv. " + zone_label(*opt.utm_zone);
    row(label.c_str(), *r.grid_convergence_deg, "deg");
  }
  if (!f.date_in_validity) out << "warning: " << f.warning << '\n';
}

void print_field_json(std::ostream& out, const FieldReport& r, const FieldOptions& opt) {
  const GeomagneticField& f = r.field;
  nlohmann::ordered_json doc;
  doc["model"] = r.model.name;
  doc["latitude_deg"] = opt.latitude_deg;
  doc["longitude_deg"] = opt.longitude_deg;
  doc["height_km"] = opt.height_km;
  doc["decimal_year"] = f.decimal_year;
  doc["total_nt"] = f.total_nt;
  doc["dip_deg"] = f.inclination_deg;
  doc["declination_deg"] = f.declination_deg;
  doc["horizontal_nt"] = f.horizontal_nt;
  doc["north_nt"] = f.north_nt;
  doc["east_nt"] = f.east_nt;
  doc["down_nt"] = f.down_nt;
  doc["date_in_validity"] = f.date_in_validity;
  doc["warning"] = f.warning.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(f.warning);
  if (r.grid_convergence_deg) {
    doc["utm_zone"] = zone_label(*opt.utm_zone);
    doc["grid_convergence_deg"] = *r.grid_convergence_deg;
  }
  out << doc.dump(2) << '\n';
}

int field_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  static constexpr const char* kUsage =
      "usage: mwdctl field --lat DEG --lon DEG [--height-km KM] [--date YEAR|YYYY-MM-DD]\n"
      "                    [--utm-zone N[N|S]] [--model FILE.COF] [--json]\n"
      "  the WMM2025 reference field at a site (height above the WGS-84 ellipsoid,\n"
      "  default 0; date default today); grid convergence when a UTM zone is given;\n"
      "  --model reads another WMM .COF file instead of the built-in WMM2025.\n";
  FieldOptions opt;
  double decimal_year = 0.0;
  try {
    ArgCursor args(argc, argv);
    std::optional<double> lat, lon;
    std::optional<std::string> zone_text;
    while (!args.done()) {
      const std::string_view a = args.next();
      if (a == "--lat")
        lat = args.number(a);
      else if (a == "--lon")
        lon = args.number(a);
      else if (a == "--height-km")
        opt.height_km = args.number(a);
      else if (a == "--date")
        opt.decimal_year = parse_field_date(args.value(a));
      else if (a == "--utm-zone")
        zone_text = std::string(args.value(a));
      else if (a == "--model")
        opt.model_path = std::string(args.value(a));
      else if (a == "--json")
        opt.json = true;
      else if (a == "-h" || a == "--help") {
        out << kUsage;
        return 0;
      } else
        throw UsageError("unknown argument '" + std::string(a) + "'");
    }
    if (!lat) throw UsageError("--lat is required");
    if (!lon) throw UsageError("--lon is required");
    if (*lat < -90.0 || *lat > 90.0) throw UsageError("--lat must be within -90..90 degrees");
    if (*lon < -180.0 || *lon > 360.0) throw UsageError("--lon must be within -180..360 degrees");
    if (opt.height_km < -10.0 || opt.height_km > 1000.0) throw UsageError("--height-km must be within -10..1000 km");
    opt.latitude_deg = *lat;
    opt.longitude_deg = *lon;
    if (zone_text) opt.utm_zone = parse_utm_zone(*zone_text, *lat);
    decimal_year = opt.decimal_year ? *opt.decimal_year : current_decimal_year();
  } catch (const std::invalid_argument& e) {  // UsageError is a runtime_error; dates and zones are invalid_argument
    err << "mwdctl field: " << e.what() << '\n' << kUsage;
    return 2;
  } catch (const UsageError& e) {
    err << "mwdctl field: " << e.what() << '\n' << kUsage;
    return 2;
  }
  try {
    const FieldReport report = compute_field_report(opt, decimal_year);
    if (opt.json && !report.field.date_in_validity) err << "mwdctl field: warning: " << report.field.warning << '\n';
    if (opt.json)
      print_field_json(out, report, opt);
    else
      print_field_text(out, report, opt);
    return 0;
  } catch (const std::exception& e) {
    err << "mwdctl field: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace mwd::tools
