#include "daemon/fit_state.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/reference_azimuth.hpp"
#include "text/json_writer.hpp"

namespace mwd::daemon {

namespace {
constexpr std::string_view kCrcPrefix = "#crc32=";
}

std::string serialize_fit_state(const FitState& s) {
  const ActiveFit& f = s.fit;
  std::string body;
  text::JsonWriter w(body);
  // One member a line, indented one space a level: the layout of the files
  // mwdd has always written (nlohmann::json's dump(1) wrote them before).
  w.pretty(1).begin().field("format", "mwdd-fit").field("version", kFitStateVersion);
  w.field("calibration", s.calibration_id);
  w.object("fit").field("id", f.id).field("order", f.polynomial.order);
  w.array("coefficients");
  for (int i = 0; i < trig_coefficient_count(f.polynomial.order); ++i)
    w.exact_element(f.polynomial.coefficients[static_cast<std::size_t>(i)]);
  w.end_array();
  w.object("station")
      .exact_field("inclination_deg", f.station_inclination_deg)
      .exact_field("azimuth_deg", f.station_azimuth_deg)
      .end();
  w.object("reference")
      .field("mode", to_string(f.reference_mode))
      .exact_field("azimuth_deg", f.reference_azimuth_deg)
      .field("given", f.reference_given)
      .end();
  w.field("utc_ns", f.utc_ns);
  w.object("residual_before")
      .exact_field("max_deg", f.residual_before_max_deg)
      .exact_field("rms_deg", f.residual_before_rms_deg)
      .end();
  w.object("residual_after")
      .exact_field("max_deg", f.residual_after_max_deg)
      .exact_field("rms_deg", f.residual_after_rms_deg)
      .end();
  w.field("samples", f.samples).field("vector_id", f.vector_id).end();
  if (s.vector && s.vector->valid) {
    const VectorSolution& v = *s.vector;
    const auto vec3 = [&w](std::string_view key, const Eigen::Vector3d& x) {
      w.array(key).exact_element(x.x()).exact_element(x.y()).exact_element(x.z()).end_array();
    };
    w.object("vector").field("id", v.id);
    vec3("bias", v.bias);
    vec3("bias_sigma", v.bias_sigma);
    w.field("stations", v.stations).exact_field("residual_rms", v.residual_rms).field("utc_ns", v.utc_ns).end();
  }
  w.array("sectors");
  for (const SectorMean& m : s.sectors)
    w.begin()
        .exact_field("toolface_deg", m.toolface_deg)
        .exact_field("azimuth_raw_deg", m.azimuth_raw_deg)
        .exact_field("inclination_deg", m.inclination_deg)
        .field("count", static_cast<std::uint64_t>(m.count))
        .end();
  w.end_array().end();
  w.finish_line();
  char line[32];
  std::snprintf(line, sizeof line, "%.*s%08x\n", static_cast<int>(kCrcPrefix.size()), kCrcPrefix.data(), crc32(body));
  return body + line;
}

namespace {

double finite(const nlohmann::json& j, const char* key) {
  const auto& v = j.at(key);
  if (!v.is_number()) throw std::runtime_error(std::string("\"") + key + "\" is not a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw std::runtime_error(std::string("\"") + key + "\" is not finite");
  return d;
}

}  // namespace

FitStateLoad parse_fit_state(std::string_view bytes) noexcept {
  FitStateLoad out;
  try {
    // The last line is the checksum of everything before it.
    if (bytes.empty() || bytes.back() != '\n') {
      out.error = "file is truncated (no final checksum line)";
      return out;
    }
    const std::size_t last = bytes.rfind('\n', bytes.size() - 2);
    const std::size_t crc_at = last == std::string_view::npos ? 0 : last + 1;
    const std::string_view crc_line = bytes.substr(crc_at, bytes.size() - crc_at - 1);
    if (crc_line.substr(0, kCrcPrefix.size()) != kCrcPrefix || crc_line.size() != kCrcPrefix.size() + 8) {
      out.error = "file is truncated or damaged (no checksum line)";
      return out;
    }
    std::uint32_t want = 0;
    const std::string_view hex = crc_line.substr(kCrcPrefix.size());
    // Written as 8 lower-case digits: anything else is damage, even a case
    // change that from_chars would read as the same number.
    for (const char c : hex)
      if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) {
        out.error = "checksum mismatch: the file is damaged";
        return out;
      }
    const auto r = std::from_chars(hex.data(), hex.data() + hex.size(), want, 16);
    const std::string_view body = bytes.substr(0, crc_at);
    if (r.ec != std::errc{} || r.ptr != hex.data() + hex.size() || crc32(body) != want) {
      out.error = "checksum mismatch: the file is damaged";
      return out;
    }
    const auto j = nlohmann::json::parse(body, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      out.error = "not a JSON document";
      return out;
    }
    if (j.value("format", std::string()) != "mwdd-fit") {
      out.error = "not an mwdd fit state file";
      return out;
    }
    const int version = j.at("version").is_number_integer() ? j.at("version").get<int>() : 0;
    if (version < 1 || version > kFitStateVersion) {
      out.error = "unsupported format version (this mwdd reads versions 1 to " + std::to_string(kFitStateVersion) + ")";
      return out;
    }
    FitState s;
    if (version >= 3) s.calibration_id = j.at("calibration").get<std::string>();
    const auto& f = j.at("fit");
    ActiveFit& a = s.fit;
    a.id = f.at("id").get<std::uint64_t>();
    const int order = f.at("order").get<int>();
    if (order < kMinTrigOrder || order > kMaxTrigOrder) throw std::runtime_error("order out of range");
    a.polynomial.order = order;
    const auto& c = f.at("coefficients");
    if (!c.is_array() || c.size() != static_cast<std::size_t>(trig_coefficient_count(order)))
      throw std::runtime_error("wrong number of coefficients");
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (!c[i].is_number() || !std::isfinite(c[i].get<double>())) throw std::runtime_error("bad coefficient");
      a.polynomial.coefficients[i] = c[i].get<double>();
    }
    a.station_inclination_deg = finite(f.at("station"), "inclination_deg");
    a.station_azimuth_deg = finite(f.at("station"), "azimuth_deg");
    const auto& ref = f.at("reference");
    const auto mode = parse_reference_mode(ref.at("mode").get<std::string>());
    if (!mode) throw std::runtime_error("unknown reference mode");
    a.reference_mode = *mode;
    a.reference_azimuth_deg = finite(ref, "azimuth_deg");
    a.reference_given = ref.at("given").get<bool>();
    a.utc_ns = f.at("utc_ns").get<std::int64_t>();
    a.residual_before_max_deg = finite(f.at("residual_before"), "max_deg");
    a.residual_before_rms_deg = finite(f.at("residual_before"), "rms_deg");
    a.residual_after_max_deg = finite(f.at("residual_after"), "max_deg");
    a.residual_after_rms_deg = finite(f.at("residual_after"), "rms_deg");
    a.samples = f.at("samples").get<std::uint64_t>();
    if (version >= 2) a.vector_id = f.at("vector_id").get<std::uint64_t>();
    if (version >= 2 && j.contains("vector")) {
      const auto& v = j.at("vector");
      VectorSolution sol;
      sol.valid = true;
      sol.id = v.at("id").get<std::uint64_t>();
      const auto vec3 = [](const nlohmann::json& a3) {
        if (!a3.is_array() || a3.size() != 3) throw std::runtime_error("a vector needs 3 numbers");
        Eigen::Vector3d out3;
        for (std::size_t i = 0; i < 3; ++i) {
          if (!a3[i].is_number() || !std::isfinite(a3[i].get<double>())) throw std::runtime_error("bad vector value");
          out3[static_cast<Eigen::Index>(i)] = a3[i].get<double>();
        }
        return out3;
      };
      sol.bias = vec3(v.at("bias"));
      sol.bias_sigma = vec3(v.at("bias_sigma"));
      sol.stations = v.at("stations").get<int>();
      sol.residual_rms = finite(v, "residual_rms");
      sol.utc_ns = v.at("utc_ns").get<std::int64_t>();
      if (sol.id == 0) throw std::runtime_error("vector solution id 0");
      s.vector = sol;
    }
    if (a.vector_id != 0 && !(s.vector && s.vector->id == a.vector_id))
      throw std::runtime_error("the fit was made on a vector solution the file does not hold");
    const auto& sec = j.at("sectors");
    if (!sec.is_array() || sec.size() > static_cast<std::size_t>(kMaxSectors))
      throw std::runtime_error("bad sector list");
    for (const auto& m : sec) {
      SectorMean sm;
      sm.toolface_deg = finite(m, "toolface_deg");
      sm.azimuth_raw_deg = finite(m, "azimuth_raw_deg");
      sm.inclination_deg = finite(m, "inclination_deg");
      sm.count = m.at("count").get<std::uint32_t>();
      s.sectors.push_back(sm);
    }
    out.state = std::move(s);
  } catch (const std::exception& e) {
    out.state.reset();
    out.error = std::string("invalid content: ") + e.what();
  }
  return out;
}

std::string sectors_csv(const FitState& s) {
  std::string out = "# mwdd sector means of the sweep behind fit " + std::to_string(s.fit.id) +
                    "; refit with: mwdctl fit FILE --angle limb --azimuth column\n"
                    "limb_deg,alpha_raw_deg,alpha_deg,inclination_deg,count\n";
  char line[160];
  for (const SectorMean& m : s.sectors) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%u\n", m.toolface_deg, m.azimuth_raw_deg,
                  s.fit.reference_azimuth_deg, m.inclination_deg, m.count);
    out += line;
  }
  return out;
}

std::string calibration_mismatch(const FitState& state, const ToolCalibration& now) {
  if (state.calibration_id == now.id) return {};
  if (state.calibration_id.empty() && now.source == ToolCalibration::Source::configuration) return {};
  return "it was made under calibration " +
         (state.calibration_id.empty() ? std::string("(unrecorded: an earlier mwdd's inline keys)")
                                       : state.calibration_id) +
         " and calibration " + now.id + " is in force now";
}

}  // namespace mwd::daemon
