#include "tools/mwdctl/fit_command.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string_view>

#include "core/angles.hpp"
#include "core/survey.hpp"
#include "tools/cli/cli_args.hpp"

namespace mwd::tools {

namespace {

constexpr const char* kAngleNames[] = {"toolface", "limb", "azimuth"};
constexpr const char* kAzimuthNames[] = {"computed", "column"};

const char* name(AngleSource a) { return kAngleNames[static_cast<int>(a)]; }
const char* name(AzimuthSource a) { return kAzimuthNames[static_cast<int>(a)]; }

ResidualStats stats(const std::vector<FitRow>& rows, double FitRow::*field) {
  ResidualStats s;
  double sum_sq = 0.0;
  for (const FitRow& r : rows) {
    const double v = r.*field;
    s.max_abs_deg = std::max(s.max_abs_deg, std::abs(v));
    sum_sq += v * v;
  }
  if (!rows.empty()) s.rms_deg = std::sqrt(sum_sq / static_cast<double>(rows.size()));
  return s;
}

std::string describe_refusal(const FitGroup& g, int order) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "fit refused: %s (order %d needs %d coefficients; %d distinct angles%s, rank %d, "
                "condition %.3g over %zu rows)",
                to_string(g.fit.status), order, trig_coefficient_count(order), g.fit.distinct_angles,
                g.fit.distinct_angles >= trig_coefficient_count(order) ? " or more" : "", g.fit.rank, g.fit.condition,
                g.fit.samples);
  return buf;
}

std::string group_label(const FitGroup& g) {
  return g.experiment ? "experiment " + std::to_string(*g.experiment) : std::string("all rows");
}

}  // namespace

std::vector<FitGroup> run_fit(const CsvTable& table, const FitOptions& opt) {
  if (opt.order < kMinTrigOrder || opt.order > kMaxTrigOrder)
    throw FitError("--order must be between 1 and 6, got " + std::to_string(opt.order));
  const bool need_raw = opt.angle == AngleSource::toolface || opt.azimuth == AzimuthSource::computed;
  if (need_raw)
    for (const char* c : {"gx", "gy", "gz", "hx", "hy", "hz"})
      if (!table.has_column(c))
        throw CsvError(table.source() + ": missing column '" + c + "' (needed for --angle " + name(opt.angle) +
                       " --azimuth " + name(opt.azimuth) + ")");
  if (opt.angle == AngleSource::limb && !table.has_column("limb_deg"))
    throw CsvError(table.source() + ": missing column 'limb_deg' (needed for --angle limb)");
  if (opt.azimuth == AzimuthSource::column && !table.has_column("alpha_raw_deg"))
    throw CsvError(table.source() + ": missing column 'alpha_raw_deg' (needed for --azimuth column)");
  if (table.rows() == 0) throw FitError(table.source() + ": no data rows");

  const bool grouped = table.has_column("experiment");
  const bool column_reference = !opt.reference_azimuth_deg && table.has_column("alpha_deg");
  std::vector<FitGroup> groups;
  auto group_for = [&](std::size_t row) -> FitGroup& {
    std::optional<long> id;
    if (grouped) {
      const double v = table.number(row, "experiment");
      if (v != std::floor(v))
        throw CsvError(table.source() + ":" + std::to_string(table.line_of(row)) +
                       ": column 'experiment' must be a whole number");
      id = static_cast<long>(v);
    }
    for (FitGroup& g : groups)
      if (g.experiment == id) return g;
    groups.push_back({});
    groups.back().experiment = id;
    return groups.back();
  };

  for (std::size_t r = 0; r < table.rows(); ++r) {
    FitGroup& g = group_for(r);
    FitRow row;
    row.line = table.line_of(r);
    Survey s;
    if (need_raw) {
      const Eigen::Vector3d gv(table.number(r, "gx"), table.number(r, "gy"), table.number(r, "gz"));
      const Eigen::Vector3d hv(table.number(r, "hx"), table.number(r, "hy"), table.number(r, "hz"));
      s = compute_survey(gv, hv);
      if (!s.ok()) throw CsvError(table.source() + ":" + std::to_string(row.line) + ": " + to_string(s.status));
    }
    row.alpha_raw_deg =
        opt.azimuth == AzimuthSource::column ? wrap_360(table.number(r, "alpha_raw_deg")) : s.azimuth_deg;
    switch (opt.angle) {
      case AngleSource::toolface: row.angle_deg = s.toolface_deg; break;
      case AngleSource::limb: row.angle_deg = table.number(r, "limb_deg"); break;
      case AngleSource::azimuth: row.angle_deg = row.alpha_raw_deg; break;
    }
    if (column_reference) row.reference_deg = wrap_360(table.number(r, "alpha_deg"));
    g.rows.push_back(row);
  }

  for (FitGroup& g : groups) {
    CircularMean ref;
    if (opt.reference_azimuth_deg) {
      g.reference_source = "option";
      for (FitRow& row : g.rows) row.reference_deg = wrap_360(*opt.reference_azimuth_deg);
    } else if (column_reference) {
      g.reference_source = "column";
    } else {
      g.reference_source = "sweep-mean";
      CircularMean m;
      for (const FitRow& row : g.rows) m.add(row.alpha_raw_deg);
      for (FitRow& row : g.rows) row.reference_deg = m.mean_deg();
    }
    std::vector<double> angles, deltas;
    for (FitRow& row : g.rows) {
      ref.add(row.reference_deg);
      row.delta_deg = angle_diff(row.reference_deg, row.alpha_raw_deg);
      angles.push_back(row.angle_deg);
      deltas.push_back(row.delta_deg);
    }
    // One reference for the whole group is the usual case: report it as given.
    const bool uniform = std::all_of(g.rows.begin(), g.rows.end(),
                                     [&](const FitRow& r) { return r.reference_deg == g.rows.front().reference_deg; });
    g.reference_azimuth_deg = uniform ? g.rows.front().reference_deg : ref.mean_deg();
    g.fit = fit_trig_polynomial(angles, deltas, opt.order, opt.limits);
    if (!g.fit.ok()) throw FitError(group_label(g) + ": " + describe_refusal(g, opt.order));
    for (FitRow& row : g.rows) {
      row.delta_fit_deg = g.fit.polynomial.evaluate_deg(row.angle_deg);
      row.alpha_corr_deg = wrap_360(row.alpha_raw_deg + row.delta_fit_deg);
      row.delta_after_deg = angle_diff(row.reference_deg, row.alpha_corr_deg);
    }
    g.before = stats(g.rows, &FitRow::delta_deg);
    g.after = stats(g.rows, &FitRow::delta_after_deg);
  }
  return groups;
}

namespace {

std::string coefficient_name(int i) {
  if (i == 0) return "a0";
  return std::string(i % 2 ? "a" : "b") + std::to_string((i + 1) / 2);
}

}  // namespace

void print_fit_text(std::ostream& out, const std::vector<FitGroup>& groups, const FitOptions& opt) {
  char buf[256];
  for (const FitGroup& g : groups) {
    std::snprintf(buf, sizeof buf, "%s: order %d, angle %s, azimuth %s, reference %.3f deg (%s)\n",
                  group_label(g).c_str(), opt.order, name(opt.angle), name(opt.azimuth), g.reference_azimuth_deg,
                  g.reference_source.c_str());
    out << buf;
    out << "   angle     alpha'     delta  delta(phi)    alpha''    delta'\n";
    for (const FitRow& r : g.rows) {
      std::snprintf(buf, sizeof buf, "%8.2f %10.3f %9.3f %11.4f %10.4f %9.4f\n", r.angle_deg, r.alpha_raw_deg,
                    r.delta_deg, r.delta_fit_deg, r.alpha_corr_deg, r.delta_after_deg);
      out << buf;
    }
    out << "coefficients (deg):";
    for (int i = 0; i < trig_coefficient_count(opt.order); ++i) {
      std::snprintf(buf, sizeof buf, " %s=%.5f", coefficient_name(i).c_str(),
                    g.fit.polynomial.coefficients[static_cast<std::size_t>(i)]);
      out << buf;
    }
    std::snprintf(buf, sizeof buf,
                  "\nrank %d, condition %.3f\nerror before: max %.3f rms %.3f deg; after: max %.3f rms "
                  "%.3f deg\n\n",
                  g.fit.rank, g.fit.condition, g.before.max_abs_deg, g.before.rms_deg, g.after.max_abs_deg,
                  g.after.rms_deg);
    out << buf;
  }
}

void print_fit_json(std::ostream& out, const std::vector<FitGroup>& groups, const FitOptions& opt) {
  using nlohmann::ordered_json;
  ordered_json doc;
  doc["groups"] = ordered_json::array();
  for (const FitGroup& g : groups) {
    ordered_json j;
    j["experiment"] = g.experiment ? ordered_json(*g.experiment) : ordered_json(nullptr);
    j["order"] = opt.order;
    j["angle"] = name(opt.angle);
    j["azimuth"] = name(opt.azimuth);
    j["reference_azimuth_deg"] = g.reference_azimuth_deg;
    j["reference_source"] = g.reference_source;
    ordered_json c;
    for (int i = 0; i < trig_coefficient_count(opt.order); ++i)
      c[coefficient_name(i)] = g.fit.polynomial.coefficients[static_cast<std::size_t>(i)];
    j["coefficients"] = c;
    j["rank"] = g.fit.rank;
    j["condition"] = g.fit.condition;
    j["rows"] = ordered_json::array();
    for (const FitRow& r : g.rows)
      j["rows"].push_back({{"angle_deg", r.angle_deg},
                           {"alpha_raw_deg", r.alpha_raw_deg},
                           {"delta_deg", r.delta_deg},
                           {"delta_fit_deg", r.delta_fit_deg},
                           {"alpha_corr_deg", r.alpha_corr_deg},
                           {"delta_after_deg", r.delta_after_deg}});
    j["before"] = {{"max_abs_deg", g.before.max_abs_deg}, {"rms_deg", g.before.rms_deg}};
    j["after"] = {{"max_abs_deg", g.after.max_abs_deg}, {"rms_deg", g.after.rms_deg}};
    doc["groups"].push_back(std::move(j));
  }
  out << doc.dump(2) << '\n';
}

int fit_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  static constexpr const char* kUsage =
      "usage: mwdctl fit FILE.csv [--reference-azimuth DEG] [--order N]\n"
      "                  [--angle toolface|limb|azimuth] [--azimuth computed|column] [--json]\n";
  FitOptions opt;
  try {
    ArgCursor args(argc, argv);
    while (!args.done()) {
      const std::string_view a = args.next();
      if (a == "--reference-azimuth")
        opt.reference_azimuth_deg = args.number(a);
      else if (a == "--order")
        opt.order = args.integer(a, kMinTrigOrder, kMaxTrigOrder);
      else if (a == "--angle") {
        const std::string_view v = args.value(a);
        if (v == "toolface")
          opt.angle = AngleSource::toolface;
        else if (v == "limb")
          opt.angle = AngleSource::limb;
        else if (v == "azimuth")
          opt.angle = AngleSource::azimuth;
        else
          throw UsageError("--angle must be toolface, limb or azimuth, got '" + std::string(v) + "'");
      } else if (a == "--azimuth") {
        const std::string_view v = args.value(a);
        if (v == "computed")
          opt.azimuth = AzimuthSource::computed;
        else if (v == "column")
          opt.azimuth = AzimuthSource::column;
        else
          throw UsageError("--azimuth must be computed or column, got '" + std::string(v) + "'");
      } else if (a == "--json")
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
  } catch (const UsageError& e) {
    err << "mwdctl fit: " << e.what() << '\n' << kUsage;
    return 2;
  }
  try {
    const CsvTable table = CsvTable::read_file(opt.path);
    const auto groups = run_fit(table, opt);
    if (opt.json)
      print_fit_json(out, groups, opt);
    else
      print_fit_text(out, groups, opt);
    return 0;
  } catch (const CsvError& e) {
    err << "mwdctl fit: " << e.what() << '\n';
    return 3;
  } catch (const FitError& e) {
    err << "mwdctl fit: " << e.what() << '\n';
    return 4;
  }
}

}  // namespace mwd::tools
