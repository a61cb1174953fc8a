#include "tools/mwdctl/vector_command.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string_view>

#include "core/angles.hpp"
#include "core/geomagnetic_model.hpp"
#include "core/survey.hpp"
#include "geo/wmm2025_embedded.hpp"
#include "tools/cli/cli_args.hpp"
#include "tools/mwdctl/field_command.hpp"

namespace mwd::tools {

namespace {

// The column that groups rows into sweeps: `station`, or the paper's `experiment`.
const char* group_column(const CsvTable& table) {
  if (table.has_column("station")) return "station";
  if (table.has_column("experiment")) return "experiment";
  return nullptr;
}

// Splits the model's "a; b" reason into separate warnings.
void add_reasons(std::vector<std::string>& warnings, const std::string& reason) {
  std::size_t start = 0;
  while (start < reason.size()) {
    const std::size_t end = reason.find("; ", start);
    warnings.push_back(reason.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 2;
  }
}

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

EarthField wmm_reference(const SiteForReference& site, std::vector<std::string>& warnings, std::string& source) {
  const double year = site.decimal_year ? *site.decimal_year : current_decimal_year();
  try {
    const GeomagneticModel model = parse_wmm_coefficients(geo::wmm2025_cof_text());
    const GeomagneticField f =
        evaluate_geomagnetic_field(model, {site.latitude_deg, site.longitude_deg, site.height_km}, year);
    if (!f.warning.empty()) warnings.push_back(f.warning);
    source = model.name + " at lat " + format("%.6f", site.latitude_deg) + ", lon " +
             format("%.6f", site.longitude_deg) + ", date " + format("%.4f", f.decimal_year);
    return {f.total_nt, f.inclination_deg};
  } catch (const GeomagneticModelError& e) {
    throw VectorError(std::string("reference field: ") + e.what());
  }
}

VectorReport run_vector(const CsvTable& table, const VectorOptions& opt) {
  for (const char* c : {"gx", "gy", "gz", "hx", "hy", "hz"})
    if (!table.has_column(c)) throw CsvError(table.source() + ": missing column '" + c + "'");
  if (table.rows() == 0) throw VectorError(table.source() + ": no data rows");

  VectorReport report;
  if (opt.reference_field) {
    report.reference = *opt.reference_field;
    report.reference_source = "option";
  } else if (opt.site) {
    report.reference = wmm_reference(*opt.site, report.warnings, report.reference_source);
  } else {
    throw VectorError("no reference field: give --reference-field TOTAL,DIP or --lat and --lon");
  }

  const char* grouping = group_column(table);
  std::vector<VectorSweep> sweeps;
  std::vector<VectorFrame> frames;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const std::string label = grouping ? table.text(r, grouping) : std::string();
    std::size_t station = 0;
    while (station < report.station_labels.size() && report.station_labels[station] != label) ++station;
    if (station == report.station_labels.size()) {
      report.station_labels.push_back(label);
      sweeps.emplace_back();
    }
    VectorFrame f{{table.number(r, "gx"), table.number(r, "gy"), table.number(r, "gz")},
                  {table.number(r, "hx"), table.number(r, "hy"), table.number(r, "hz")}};
    const Survey s = compute_survey(f.g, f.h);
    if (!s.ok()) throw CsvError(table.source() + ":" + std::to_string(table.line_of(r)) + ": " + to_string(s.status));
    sweeps[station].frames.push_back(f);
    frames.push_back(f);
    report.rows.push_back({table.line_of(r), station, s.azimuth_deg, 0.0});
  }

  // A reference in other units than the file (nT against counts) cannot fit.
  double mean_field = 0.0;
  for (const VectorFrame& f : frames) mean_field += f.h.norm() / static_cast<double>(frames.size());
  if (std::abs(mean_field / report.reference.total - 1.0) > 0.5)
    report.warnings.push_back("the mean measured field " + format("%.4g", mean_field) +
                              " is far from the reference total " + format("%.4g", report.reference.total) +
                              ": are they in the same units?");

  report.fit = fit_vector_model(sweeps, report.reference, opt.limits);
  if (!report.fit.ok()) throw VectorError("vector fit refused: " + std::string(to_string(report.fit.status)));
  add_reasons(report.warnings, report.fit.reason);
  for (std::size_t i = 0; i < report.rows.size(); ++i)
    report.rows[i].azimuth_corrected_deg = vector_corrected_azimuth_deg(frames[i].g, frames[i].h, report.fit.bias);
  return report;
}

namespace {

nlohmann::ordered_json station_value(const std::string& label) {
  if (label.empty()) return nullptr;
  double v = 0.0;
  const auto [p, ec] = std::from_chars(label.data(), label.data() + label.size(), v);
  if (ec == std::errc{} && p == label.data() + label.size() && std::isfinite(v)) {
    if (v == std::floor(v) && std::abs(v) < 1e15) return static_cast<long long>(v);
    return v;
  }
  return label;
}

// JSON has no infinity: an unobservable sigma is null.
nlohmann::ordered_json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

std::string station_name(const VectorReport& r, std::size_t i) {
  return r.station_labels[i].empty() ? std::string("all rows") : "station " + r.station_labels[i];
}

}  // namespace

void print_vector_text(std::ostream& out, const VectorReport& r) {
  char buf[256];
  const VectorFit& f = r.fit;
  std::snprintf(buf, sizeof buf, "reference field %.3f, dip %.4f deg (%s)\n", r.reference.total, r.reference.dip_deg,
                r.reference_source.c_str());
  out << buf;
  std::snprintf(buf, sizeof buf,
                "bias (%.3f, %.3f, %.3f) sigma (%.4g, %.4g, %.4g); residual rms %.4g per axis, %d iterations\n",
                f.bias.x(), f.bias.y(), f.bias.z(), f.bias_sigma.x(), f.bias_sigma.y(), f.bias_sigma.z(),
                f.residual_rms, f.iterations);
  out << buf;
  for (std::size_t s = 0; s < f.stations.size(); ++s) {
    std::snprintf(buf, sizeof buf, "%s: %zu rows, inclination %.3f deg, azimuth %.3f deg sigma %.4g deg\n",
                  station_name(r, s).c_str(), f.stations[s].frames, f.stations[s].inclination_deg,
                  f.stations[s].azimuth_deg, f.stations[s].azimuth_sigma_deg);
    out << buf;
  }
  out << (f.weak ? "WEAK: do not use this bias\n" : "");
  for (const std::string& w : r.warnings) out << "warning: " << w << '\n';
  out << "  line  station    alpha_raw  alpha_vector\n";
  for (const VectorRow& row : r.rows) {
    std::snprintf(buf, sizeof buf, "%6zu  %-8s %10.3f %13.3f\n", row.line,
                  r.station_labels[row.station].empty() ? "-" : r.station_labels[row.station].c_str(),
                  row.azimuth_raw_deg, row.azimuth_corrected_deg);
    out << buf;
  }
}

void print_vector_json(std::ostream& out, const VectorReport& r) {
  using nlohmann::ordered_json;
  const VectorFit& f = r.fit;
  ordered_json doc;
  doc["bias"] = {f.bias.x(), f.bias.y(), f.bias.z()};
  doc["bias_sigma"] = {finite_or_null(f.bias_sigma.x()), finite_or_null(f.bias_sigma.y()),
                       finite_or_null(f.bias_sigma.z())};
  doc["reference_field"] = {
      {"total", r.reference.total}, {"dip_deg", r.reference.dip_deg}, {"source", r.reference_source}};
  doc["stations"] = ordered_json::array();
  for (std::size_t s = 0; s < f.stations.size(); ++s)
    doc["stations"].push_back({{"station", station_value(r.station_labels[s])},
                               {"inclination_deg", f.stations[s].inclination_deg},
                               {"azimuth_deg", f.stations[s].azimuth_deg},
                               {"azimuth_sigma_deg", finite_or_null(f.stations[s].azimuth_sigma_deg)}});
  doc["residual_rms"] = f.residual_rms;
  doc["weak"] = f.weak;
  doc["warnings"] = r.warnings;
  doc["rows"] = ordered_json::array();
  for (const VectorRow& row : r.rows)
    doc["rows"].push_back({{"station", station_value(r.station_labels[row.station])},
                           {"azimuth_raw_deg", row.azimuth_raw_deg},
                           {"azimuth_corrected_deg", row.azimuth_corrected_deg}});
  out << doc.dump(2) << '\n';
}

int vector_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  static constexpr const char* kUsage =
      "usage: mwdctl vector FILE.csv (--reference-field TOTAL,DIP_DEG | --lat DEG --lon DEG\n"
      "                    [--height-km KM] [--date YEAR|YYYY-MM-DD]) [--max-bias-sigma S]\n"
      "                    [--max-azimuth-sigma DEG] [--json]\n"
      "  columns gx,gy,gz,hx,hy,hz and optionally station (or experiment): one sweep per station.\n"
      "  Units are the file's; --reference-field and --max-bias-sigma are in the magnetometer's\n"
      "  units (--lat/--lon give nT from WMM2025). Exit 0 ok, 2 usage, 3 input, 4 fit refused,\n"
      "  5 fitted but weak (a sigma over its limit: do not use the bias).\n";
  VectorOptions opt;
  std::optional<double> lat, lon, height_km, year;
  try {
    ArgCursor args(argc, argv);
    while (!args.done()) {
      const std::string_view a = args.next();
      if (a == "--reference-field") {
        const std::string v(args.value(a));
        const std::size_t comma = v.find(',');
        if (comma == std::string::npos) throw UsageError("--reference-field wants TOTAL,DIP_DEG, got '" + v + "'");
        std::string total_text = v.substr(0, comma), dip_text = v.substr(comma + 1);
        char* parts[] = {total_text.data(), dip_text.data()};
        ArgCursor pair(2, parts);
        const double total = pair.number("--reference-field total");
        const double dip = pair.number("--reference-field dip");
        if (!(total > 0.0) || !(std::abs(dip) < 90.0))
          throw UsageError("--reference-field: total must be positive and dip within (-90, 90), got '" + v + "'");
        opt.reference_field = EarthField{total, dip};
      } else if (a == "--lat")
        lat = args.number(a);
      else if (a == "--lon")
        lon = args.number(a);
      else if (a == "--height-km")
        height_km = args.number(a);
      else if (a == "--date")
        year = parse_field_date(args.value(a));
      else if (a == "--max-bias-sigma")
        opt.limits.max_bias_sigma_nt = args.number(a);
      else if (a == "--max-azimuth-sigma")
        opt.limits.max_azimuth_sigma_deg = args.number(a);
      else if (a == "--json")
        opt.json = true;
      else if (a == "-h" || a == "--help") {
        out << kUsage;
        return 0;
      } else if (!a.empty() && a.front() == '-')
        throw UsageError("unknown option '" + std::string(a) + "'");
      else if (opt.path.empty())
        opt.path = a;
      else
        throw UsageError("more than one input file given");
    }
    if (opt.path.empty()) throw UsageError("no input file given");
    const bool any_site = lat || lon || height_km || year;
    if (opt.reference_field && any_site) throw UsageError("give either --reference-field or --lat/--lon, not both");
    if (any_site && !(lat && lon)) throw UsageError("--lat and --lon go together");
    if (!opt.reference_field && !any_site)
      throw UsageError("no reference field: give --reference-field TOTAL,DIP_DEG or --lat and --lon");
    if (any_site) opt.site = SiteForReference{*lat, *lon, height_km.value_or(0.0), year};
  } catch (const UsageError& e) {
    err << "mwdctl vector: " << e.what() << '\n' << kUsage;
    return 2;
  } catch (const FieldDateError& e) {
    err << "mwdctl vector: " << e.what() << '\n' << kUsage;
    return 2;
  }
  try {
    const CsvTable table = CsvTable::read_file(opt.path);
    const VectorReport report = run_vector(table, opt);
    if (opt.json)
      print_vector_json(out, report);
    else
      print_vector_text(out, report);
    if (report.fit.weak) {
      err << "mwdctl vector: the solution is weak, do not use the bias: " << report.fit.reason << '\n';
      return 5;
    }
    return 0;
  } catch (const CsvError& e) {
    err << "mwdctl vector: " << e.what() << '\n';
    return 3;
  } catch (const VectorError& e) {
    err << "mwdctl vector: " << e.what() << '\n';
    return 4;
  }
}

}  // namespace mwd::tools
