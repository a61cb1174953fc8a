// vector_figures: the figures table of the "vector interference model" issue.
//
// Every figure is measured on wells simulated by mwd-sim's own tool model
// (mwd::sim::ToolModel) at the "multi-station" scenario's scale, noise, field
// and bias, its integer counts converted to g and nT by mwdd's default
// calibration. Seeded and deterministic (except the timings). Prints a
// fixed-width table (or, with --json, one JSON document); the last line says
// which targets were missed. Exits 0 when every target is met, 1 when any
// figure printed FAIL, 2 on a usage error.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/angles.hpp"
#include "core/calibration.hpp"
#include "core/frame_processor.hpp"
#include "core/survey.hpp"
#include "core/sweep_collector.hpp"
#include "core/sweep_fit.hpp"
#include "core/vector_model.hpp"
#include "sim/tool_model.hpp"
#include "tools/mwdctl/paper_table1.hpp"

namespace {

using json = nlohmann::json;
using mwd::angle_diff;

bool g_text = true;  // false with --json: the table is not printed

__attribute__((format(printf, 1, 2))) void say(const char* fmt, ...) {
  if (!g_text) return;
  va_list args;
  va_start(args, fmt);
  std::vprintf(fmt, args);
  va_end(args);
}

// ---- targets ---------------------------------------------------------------

struct Target {
  std::string name;
  double measured;
  std::string relation;  // "<=", ">=" or "==" (for flags: 1 true, 0 false)
  double bound;
  bool pass;
};

std::vector<Target> g_targets;

// Records a target and returns the "target ... PASS/FAIL" text for the table.
std::string check(const std::string& name, double measured, const std::string& relation, double bound) {
  bool pass = false;
  if (relation == "<=")
    pass = measured <= bound;
  else if (relation == ">=")
    pass = measured >= bound;
  else
    pass = measured == bound;
  g_targets.push_back({name, measured, relation, bound, pass});
  char buf[96];
  if (relation == "==")
    std::snprintf(buf, sizeof buf, "target %-8s %s", bound != 0.0 ? "true" : "false", pass ? "PASS" : "FAIL");
  else
    std::snprintf(buf, sizeof buf, "target %s %-5g %s", relation.c_str(), bound, pass ? "PASS" : "FAIL");
  return buf;
}

json vec_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// ---- the simulated tool ------------------------------------------------------

struct Pose {
  double inclination_deg;
  double azimuth_deg;
};

constexpr int kFramesPerRotation = 360;
const Pose kCalibration{90.0, 30.0};
// The tests' eight other stations (tests/core/vector_model_test.cpp) and one
// at exactly I = 15, the issue's lower bound ("at inclinations of 15 deg and more").
const Pose kOtherStations[] = {{3.0, 120.0}, {15.0, 300.0}, {20.0, 200.0},  {30.0, 300.0}, {45.0, 10.0},
                               {60.0, 75.0}, {75.0, 250.0}, {110.0, 160.0}, {135.0, 330.0}};

// mwdd's default calibration (config/mwdd.toml): 1/16384 g and 2.5 nT per count.
mwd::SensorCalibration default_calibration() {
  mwd::SensorCalibration c;
  c.accelerometer.scale = Eigen::Vector3d::Constant(6.103515625e-05);
  c.magnetometer.scale = Eigen::Vector3d::Constant(2.5);
  return c;
}

struct Sample {
  mwd::Frame frame;
  mwd::Attitude truth;
  std::size_t station = 0;
};

struct Simulator {
  mwd::sim::ToolModelConfig base = mwd::sim::scenario("multi-station");
  mwd::SensorCalibration calibration = default_calibration();
  std::size_t saturated = 0;

  double dt_s() const { return 60.0 / (base.rpm * kFramesPerRotation); }

  // n frames at t = k * dt from a tool model of the given stations and seed.
  std::vector<Sample> run(const std::vector<mwd::sim::SimStation>& stations, std::size_t n, std::uint32_t seed) {
    mwd::sim::ToolModelConfig cfg = base;
    cfg.stations = stations;
    cfg.seed = seed;
    mwd::sim::ToolModel tool(cfg);
    std::vector<Sample> out;
    out.reserve(n);
    const double dt = dt_s();
    for (std::size_t k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) * dt;
      const mwd::sim::SimSample s = tool.sample(t);
      saturated += s.saturated ? 1u : 0u;
      Sample x;
      x.frame.mono_ns = std::llround(t * 1e9);
      x.frame.utc_ns = 1'750'000'000'000'000'000 + x.frame.mono_ns;
      x.frame.seq = k;
      x.frame.g = calibration.gravity(Eigen::Vector3d(s.g[0], s.g[1], s.g[2]));
      x.frame.h = calibration.field(Eigen::Vector3d(s.h[0], s.h[1], s.h[2]));
      x.truth = s.truth;
      x.station = s.station;
      out.push_back(x);
    }
    return out;
  }

  std::vector<Sample> rotate(Pose p, int turns, std::uint32_t seed) {
    return run({mwd::sim::SimStation{p.inclination_deg, p.azimuth_deg, 0.0, 0.0}},
               static_cast<std::size_t>(turns * kFramesPerRotation), seed);
  }
};

mwd::VectorSweep to_sweep(const std::vector<Sample>& samples) {
  mwd::VectorSweep sweep;
  sweep.frames.reserve(samples.size());
  for (const Sample& s : samples) sweep.frames.push_back({s.frame.g, s.frame.h});
  return sweep;
}

struct Station {
  Pose pose;
  std::vector<Sample> samples;
};

// ---- carrying a bias (and the seed polynomial) to other stations --------------

struct StationRow {
  Pose pose;
  double vs_true_bias_worst = 0.0;  // |estimated-bias correction - true-bias correction|
  double vs_truth_worst = 0.0;
  double vs_truth_mean = 0.0;    // signed, circular mean of the station
  double true_bias_worst = 0.0;  // the true-bias correction alone: the noise floor
  double true_bias_mean = 0.0;
  double raw_worst = 0.0;
  double seed_worst = 0.0;  // raw + the seed polynomial's delta(toolface)
};

struct Carry {
  std::vector<StationRow> rows;
  double vs_true_bias_all = 0.0;
  double frame_ge15 = 0.0, mean_ge15 = 0.0;
  double frame_ge20 = 0.0, mean_ge20 = 0.0;
  double seed_worst_ge15 = 0.0, seed_best_ge15 = 1e9;
};

Carry carry(const std::vector<Station>& stations, const Eigen::Vector3d& bias, const Eigen::Vector3d& true_bias,
            const mwd::TrigPolynomial* seed = nullptr) {
  Carry c;
  for (const Station& st : stations) {
    StationRow r;
    r.pose = st.pose;
    mwd::CircularMean est_mean, true_mean;
    const double truth = st.pose.azimuth_deg;
    for (const Sample& s : st.samples) {
      const double est = mwd::vector_corrected_azimuth_deg(s.frame.g, s.frame.h, bias);
      const double tb = mwd::vector_corrected_azimuth_deg(s.frame.g, s.frame.h, true_bias);
      r.vs_true_bias_worst = std::max(r.vs_true_bias_worst, std::abs(angle_diff(est, tb)));
      r.vs_truth_worst = std::max(r.vs_truth_worst, std::abs(angle_diff(est, truth)));
      r.true_bias_worst = std::max(r.true_bias_worst, std::abs(angle_diff(tb, truth)));
      est_mean.add(est);
      true_mean.add(tb);
      const mwd::Survey raw = mwd::compute_survey(s.frame.g, s.frame.h);
      r.raw_worst = std::max(r.raw_worst, std::abs(angle_diff(raw.azimuth_deg, truth)));
      if (seed) {
        const double corrected = mwd::wrap_360(raw.azimuth_deg + seed->evaluate_deg(raw.toolface_deg));
        r.seed_worst = std::max(r.seed_worst, std::abs(angle_diff(corrected, truth)));
      }
    }
    r.vs_truth_mean = angle_diff(est_mean.mean_deg(), truth);
    r.true_bias_mean = angle_diff(true_mean.mean_deg(), truth);
    c.vs_true_bias_all = std::max(c.vs_true_bias_all, r.vs_true_bias_worst);
    if (st.pose.inclination_deg >= 15.0) {
      c.frame_ge15 = std::max(c.frame_ge15, r.vs_truth_worst);
      c.mean_ge15 = std::max(c.mean_ge15, std::abs(r.vs_truth_mean));
      c.seed_worst_ge15 = std::max(c.seed_worst_ge15, r.seed_worst);
      c.seed_best_ge15 = std::min(c.seed_best_ge15, r.seed_worst);
    }
    if (st.pose.inclination_deg >= 20.0) {
      c.frame_ge20 = std::max(c.frame_ge20, r.vs_truth_worst);
      c.mean_ge20 = std::max(c.mean_ge20, std::abs(r.vs_truth_mean));
    }
    c.rows.push_back(r);
  }
  return c;
}

json carry_json(const Carry& c) {
  json rows = json::array();
  for (const StationRow& r : c.rows)
    rows.push_back({{"inclination_deg", r.pose.inclination_deg},
                    {"azimuth_deg", r.pose.azimuth_deg},
                    {"worst_vs_true_bias_deg", r.vs_true_bias_worst},
                    {"worst_vs_truth_deg", r.vs_truth_worst},
                    {"mean_error_deg", r.vs_truth_mean},
                    {"true_bias_worst_deg", r.true_bias_worst},
                    {"true_bias_mean_deg", r.true_bias_mean},
                    {"raw_worst_deg", r.raw_worst},
                    {"seed_polynomial_worst_deg", r.seed_worst}});
  return {{"stations", rows},
          {"worst_vs_true_bias_deg", c.vs_true_bias_all},
          {"worst_frame_ge15_deg", c.frame_ge15},
          {"worst_mean_ge15_deg", c.mean_ge15},
          {"worst_frame_ge20_deg", c.frame_ge20},
          {"worst_mean_ge20_deg", c.mean_ge20}};
}

void print_fit_line(const char* label, const mwd::VectorFit& f, const Eigen::Vector3d& true_bias) {
  say("   %-28s status %s, weak %s, %d iterations, rms %.1f nT\n", label, mwd::to_string(f.status),
      f.weak ? "yes" : "no", f.iterations, f.residual_rms);
  say("   %-28s (%9.1f, %9.1f, %9.1f) nT, error (%+.1f, %+.1f, %+.1f)\n", "bias found", f.bias.x(), f.bias.y(),
      f.bias.z(), f.bias.x() - true_bias.x(), f.bias.y() - true_bias.y(), f.bias.z() - true_bias.z());
  say("   %-28s (%9.3g, %9.3g, %9.3g) nT\n", "bias sigma", f.bias_sigma.x(), f.bias_sigma.y(), f.bias_sigma.z());
  for (std::size_t i = 0; i < f.stations.size(); ++i)
    say("   %-28s I %.2f A %.3f deg, sigma %.3g deg\n", ("station " + std::to_string(i + 1)).c_str(),
        f.stations[i].inclination_deg, f.stations[i].azimuth_deg, f.stations[i].azimuth_sigma_deg);
  if (f.weak) say("   %-28s %s\n", "weak because", f.reason.c_str());
}

json fit_json(const mwd::VectorFit& f) {
  json st = json::array();
  for (const mwd::VectorStationResult& s : f.stations)
    st.push_back({{"inclination_deg", s.inclination_deg},
                  {"azimuth_deg", s.azimuth_deg},
                  {"azimuth_sigma_deg", s.azimuth_sigma_deg}});
  return {{"status", mwd::to_string(f.status)},
          {"weak", f.weak},
          {"reason", f.reason},
          {"bias", vec_json(f.bias)},
          {"bias_sigma", vec_json(f.bias_sigma)},
          {"residual_rms", f.residual_rms},
          {"iterations", f.iterations},
          {"stations", st}};
}

// ---- the seed polynomial at the calibration station ----------------------------

// What mwdd's `fixed` mode does with a given azimuth: the collector's sector
// means of one sweep, fitted against the reference.
bool fit_seed_polynomial(const std::vector<Sample>& samples, double reference_deg, mwd::SweepFit& out) {
  const mwd::SweepConfig config;
  mwd::SweepCollector collector(config);
  for (const Sample& s : samples) {
    if (collector.add(mwd::compute_survey(s.frame.g, s.frame.h), s.frame.mono_ns) == mwd::SweepEvent::complete) {
      mwd::SweepReference ref;
      ref.azimuth_deg = reference_deg;
      ref.mode = mwd::ReferenceMode::fixed;
      ref.given = true;
      out = mwd::fit_sweep(collector.sweep(), ref, config.order, mwd::TrigFitLimits{});
      return out.fit.ok();
    }
  }
  return false;
}

// ---- the paper's data ----------------------------------------------------------

using PaperRow = mwd::tools::PaperTable1Row;

std::vector<PaperRow> load_paper(const std::string& path, std::string& error) {
  try {
    return mwd::tools::read_paper_table1(path);
  } catch (const mwd::tools::CsvError& e) {
    error = e.what();
    return {};
  }
}

// ---- timing --------------------------------------------------------------------

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct ProcessTiming {
  double mean_ns = 0.0;
  double median_ns = 0.0;  // per frame, timed one by one
  double worst_us = 0.0;   // the slowest single frame (machine noise included)
  double p999_ns = 0.0;
  double sweep_frame_us = 0.0;  // mean of the frames that complete a sweep (refit, and solve in vector mode)
  std::uint64_t refits = 0;
};

ProcessTiming time_process(const mwd::ProcessorConfig& config, const std::vector<Sample>& samples) {
  ProcessTiming t;
  double sink = 0.0;
  {
    mwd::FrameProcessor p(config);
    const auto t0 = std::chrono::steady_clock::now();
    for (const Sample& s : samples) sink += p.process(s.frame).correction.azimuth_deg;
    t.mean_ns = ms_since(t0) * 1e6 / static_cast<double>(samples.size());
    t.refits = p.fits_installed() + p.fits_refused();
  }
  {
    // A second pass timing every frame: the median frame and the worst one.
    mwd::FrameProcessor p(config);
    std::vector<double> each;
    each.reserve(samples.size());
    double sweep_sum = 0.0;
    std::size_t sweeps = 0;
    for (const Sample& s : samples) {
      const auto t0 = std::chrono::steady_clock::now();
      const mwd::ProcessedFrame out = p.process(s.frame);
      const double ns = ms_since(t0) * 1e6;
      sink += out.correction.azimuth_deg;
      each.push_back(ns);
      if (out.sweep_event == mwd::SweepEvent::complete) {
        sweep_sum += ns;
        ++sweeps;
      }
    }
    t.sweep_frame_us = sweeps ? sweep_sum / static_cast<double>(sweeps) / 1e3 : 0.0;
    std::sort(each.begin(), each.end());
    t.worst_us = each.back() / 1e3;
    t.median_ns = each[each.size() / 2];
    t.p999_ns = each[each.size() * 999 / 1000];
  }
  if (sink == 1.2345) std::printf(" ");  // keeps the work observable
  return t;
}

// ---- the program: its arguments, then one function per section of the table ---

struct Options {
  bool json = false;                    // --json: one JSON document instead of the table
  std::string data_dir = MWD_DATA_DIR;  // --data DIR: where paper/paper_table1.csv is
};

// Reads the arguments into out; prints the usage and returns false on anything else.
bool parse_args(int argc, char** argv, Options& out) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) {
      out.json = true;
    } else if (std::strcmp(argv[i], "--data") == 0 && i + 1 < argc) {
      out.data_dir = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--json] [--data DIR]\n", argv[0]);
      return false;
    }
  }
  return true;
}

// What the sections share: the simulated tool and its truth, the other
// stations' frames, the calibration sweep at I 90, A 30 and its fit, and the
// JSON document the sections fill in.
struct Figures {
  Simulator sim;
  Eigen::Vector3d true_bias = sim.base.interference.bias;
  mwd::EarthField true_field = sim.base.field;
  std::vector<Station> others;                 // one rotation at each of kOtherStations
  std::vector<Sample> calib;                   // one rotation at kCalibration (figures 1, 2, 5)
  std::vector<mwd::VectorSweep> calib_sweeps;  // calib as the one sweep of a solve
  mwd::VectorFit fit1;                         // its fit with the exact field (figures 1, 3)
  json doc;
};

// The heading: the tool, the field and the calibration every figure uses.
void print_heading(Figures& f) {
  const mwd::sim::ToolModelConfig& base = f.sim.base;
  say("Vector interference model: figures (mwd-sim tool model, scenario \"multi-station\")\n");
  say("  tool: %.0f counts/g, %.2f counts/nT, noise %.4f g and %.0f nT per axis, bias (%.0f, %.0f, %.0f) nT\n",
      base.counts_per_g, base.counts_per_nt, base.gravity_noise_g, base.field_noise_nt, f.true_bias.x(),
      f.true_bias.y(), f.true_bias.z());
  say("  field %.0f nT dip %.1f deg; %.0f rpm, %d frames per rotation (dt %.4f s); calibration 1/16384 g, 2.5 nT per "
      "count\n",
      f.true_field.total, f.true_field.dip_deg, base.rpm, kFramesPerRotation, f.sim.dt_s());
  f.doc["tool"] = {{"counts_per_g", base.counts_per_g},        {"counts_per_nt", base.counts_per_nt},
                   {"gravity_noise_g", base.gravity_noise_g},  {"field_noise_nt", base.field_noise_nt},
                   {"bias_nt", vec_json(f.true_bias)},         {"field_nt", f.true_field.total},
                   {"dip_deg", f.true_field.dip_deg},          {"rpm", base.rpm},
                   {"frames_per_rotation", kFramesPerRotation}};
}

// The other stations' frames are drawn once and shared by every figure, so
// that the figures differ only by the bias applied. One rotation each.
void draw_other_stations(Figures& f) {
  std::uint32_t seed = 1000;
  for (const Pose& p : kOtherStations) f.others.push_back({p, f.sim.rotate(p, 1, ++seed)});
}

// 1, first lines: the calibration sweep's fit with the exact field. Returns the
// bias error (largest component, nT).
double figure1_calibration_fit(Figures& f) {
  say("\n1. One sweep at I 90, A 30 (%d frames), exact reference field\n", kFramesPerRotation);
  f.calib = f.sim.rotate(kCalibration, 1, 11);
  f.calib_sweeps = {to_sweep(f.calib)};
  f.fit1 = mwd::fit_vector_model(f.calib_sweeps, f.true_field);
  print_fit_line("fit", f.fit1, f.true_bias);
  const double bias_error = (f.fit1.bias - f.true_bias).cwiseAbs().maxCoeff();
  say("   %-28s %9.1f nT                      %s\n", "bias error, largest comp.", bias_error,
      check("1 bias error (nT)", bias_error, "<=", 50.0).c_str());
  say("   %-28s %9.2f nT\n", "bias sigma, largest", f.fit1.bias_sigma.maxCoeff());
  return bias_error;
}

// 1, the table of the bias carried to the other stations, and its summary.
void figure1_carried_table(const Carry& c1) {
  say("\n   Carried to the other stations (one rotation each); errors in degrees, worst over frames:\n");
  say("   station       | est. bias vs |  est. bias vs truth  | true bias vs truth  |   raw | seed poly\n");
  say("   I      A      | true bias    |   worst  mean error  |  worst  mean error  | worst |     worst\n");
  say("   --------------+--------------+----------------------+---------------------+-------+----------\n");
  for (const StationRow& r : c1.rows)
    say("   %5.1f  %5.1f  | %10.4f   | %7.3f   %+9.4f   | %6.3f   %+9.4f  | %5.1f | %9.2f%s\n", r.pose.inclination_deg,
        r.pose.azimuth_deg, r.vs_true_bias_worst, r.vs_truth_worst, r.vs_truth_mean, r.true_bias_worst,
        r.true_bias_mean, r.raw_worst, r.seed_worst, r.pose.inclination_deg == 15.0 ? "  <- I = 15" : "");
  say("   summary:\n");
  say("   %-46s %7.4f deg  %s\n", "worst frame vs true-bias correction (all)", c1.vs_true_bias_all,
      check("1 worst frame vs true-bias correction, all stations (deg)", c1.vs_true_bias_all, "<=", 0.1).c_str());
  say("   %-46s %7.4f deg  %s\n", "worst frame vs truth, I >= 15", c1.frame_ge15,
      check("1 worst frame vs truth, I >= 15 (deg)", c1.frame_ge15, "<=", 0.5).c_str());
  say("   %-46s %7.4f deg  %s\n", "worst station mean vs truth, I >= 15", c1.mean_ge15,
      check("1 worst station mean vs truth, I >= 15 (deg)", c1.mean_ge15, "<=", 0.15).c_str());
  say("   %-46s %7.4f deg  (info: the tests' stations, I >= 20)\n", "worst frame vs truth, I >= 20", c1.frame_ge20);
  say("   %-46s %7.4f deg  (info)\n", "worst station mean vs truth, I >= 20", c1.mean_ge20);
  double floor15 = 0.0;
  for (const StationRow& r : c1.rows)
    if (r.pose.inclination_deg == 15.0) floor15 = r.true_bias_worst;
  say("   noise floor: the TRUE bias alone leaves %.3f deg at I = 15 and %.3f deg at I = 3 (worst frame)\n", floor15,
      c1.rows.front().true_bias_worst);
}

// 1, the seed polynomial fitted at the calibration station: at its own station
// (fresh frames) it works; elsewhere it does not carry.
void figure1_seed_polynomial(bool seed_ok, const mwd::SweepFit& seed_fit, const std::vector<Sample>& seed_samples,
                             const Carry& c1, json& fig1) {
  say("\n   The seed polynomial alone (fixed mode, reference azimuth 30, order 3, fitted at I 90 A 30):\n");
  if (!seed_ok) {
    say("   the seed fit was refused: %s\n", mwd::to_string(seed_fit.fit.status));
    check("1 seed polynomial fitted", 0.0, "==", 1.0);
    return;
  }
  const mwd::TrigPolynomial& poly = seed_fit.fit.polynomial;
  say("   coefficients a0..b3: ");
  for (int i = 0; i < mwd::trig_coefficient_count(poly.order); ++i)
    say("%+.3f ", poly.coefficients[static_cast<std::size_t>(i)]);
  say("\n   residual at its sweep: rms %.3f deg, max %.3f deg (before: max %.2f deg)\n", seed_fit.fit.residual_rms,
      seed_fit.fit.residual_max_abs, seed_fit.before_max_abs_deg);
  double own_worst = 0.0;
  for (const Sample& s : seed_samples) {
    const mwd::Survey raw = mwd::compute_survey(s.frame.g, s.frame.h);
    own_worst =
        std::max(own_worst,
                 std::abs(angle_diff(raw.azimuth_deg + poly.evaluate_deg(raw.toolface_deg), kCalibration.azimuth_deg)));
  }
  say("   at its own station (2 fresh rotations): worst frame %.3f deg\n", own_worst);
  say("   carried (column 'seed poly' above), I >= 15: %.1f .. %.1f deg   %s\n", c1.seed_best_ge15, c1.seed_worst_ge15,
      check("1 seed polynomial carried, worst at I >= 15 (deg; issue: tens of degrees)", c1.seed_worst_ge15, ">=", 10.0)
          .c_str());
  fig1["seed_polynomial"] = {
      {"coefficients", std::vector<double>(poly.coefficients.begin(),
                                           poly.coefficients.begin() + mwd::trig_coefficient_count(poly.order))},
      {"own_station_worst_deg", own_worst},
      {"carried_worst_ge15_deg", c1.seed_worst_ge15}};
}

// One station of the well through FrameProcessor (figure 1's last table).
struct WellRow {
  std::size_t frames = 0, no_model = 0, installs = 0, weak = 0, fits = 0;
  double worst = 0.0, worst_last2 = 0.0, worst_vector = 0.0;
  std::map<mwd::CorrectionModel, std::size_t> models;
  mwd::CorrectionModel last = mwd::CorrectionModel::none;
  int solution_stations = 0;
};

// 1, the same well through FrameProcessor in vector mode, station after station.
void figure1_frame_processor(Figures& f, json& fig1) {
  constexpr int kTurnsPerStation = 3;
  say("\n   mwd::FrameProcessor, reference mode vector, over the whole well (%d rotations per station,\n"
      "   station after station, the calibration station first; station window %d frames):\n",
      kTurnsPerStation, kFramesPerRotation);
  std::vector<mwd::sim::SimStation> well;
  std::vector<Pose> poses{kCalibration};
  for (const Pose& p : kOtherStations) poses.push_back(p);
  const double station_s = kTurnsPerStation * 60.0 / f.sim.base.rpm;
  for (const Pose& p : poses) well.push_back({p.inclination_deg, p.azimuth_deg, station_s, 0.0});
  const std::vector<Sample> frames =
      f.sim.run(well, poses.size() * static_cast<std::size_t>(kTurnsPerStation * kFramesPerRotation), 77);

  mwd::ProcessorConfig config;
  config.reference_mode = mwd::ReferenceMode::vector;
  config.reference_field = f.true_field;
  config.station.window_frames = kFramesPerRotation;
  mwd::FrameProcessor p(config);

  std::vector<WellRow> rows(poses.size());
  double slowest_sweep_ms = 0.0;
  for (const Sample& s : frames) {
    const auto t0 = std::chrono::steady_clock::now();
    const mwd::ProcessedFrame out = p.process(s.frame);
    if (out.sweep_event == mwd::SweepEvent::complete) slowest_sweep_ms = std::max(slowest_sweep_ms, ms_since(t0));
    WellRow& r = rows[s.station];
    const double truth = poses[s.station].azimuth_deg;
    ++r.frames;
    r.installs += out.vector_event == mwd::VectorEvent::installed;
    r.weak += out.vector_event == mwd::VectorEvent::weak;
    r.fits += out.fit_event == mwd::FitEvent::installed;
    ++r.models[out.model];
    r.last = out.model;
    if (out.model == mwd::CorrectionModel::none) {
      ++r.no_model;
    } else {
      const double e = std::abs(angle_diff(out.correction.azimuth_deg, truth));
      r.worst = std::max(r.worst, e);
      if (r.frames > static_cast<std::size_t>(kFramesPerRotation)) r.worst_last2 = std::max(r.worst_last2, e);
    }
    if (out.has_vector)
      r.worst_vector = std::max(r.worst_vector, std::abs(angle_diff(out.vector_survey.azimuth_deg, truth)));
    r.solution_stations = p.vector()->solution().valid ? p.vector()->solution().stations : 0;
  }
  say("   station       | frames | no  | compensated vs truth  | h-b only | vector  | fits | model at end      | "
      "stations\n");
  say("   I      A      |        | mdl | worst   last 2 turns  |    worst | inst/wk |      |                   | in "
      "sol.\n");
  say("   "
      "--------------+--------+-----+-----------------------+----------+---------+------+-------------------+--------"
      "\n");
  double worst_ge15 = 0.0;
  json wj = json::array();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const WellRow& r = rows[i];
    say("   %5.1f  %5.1f  | %6zu | %3zu | %6.3f   %6.3f       | %8.3f | %3zu/%-3zu | %4zu | %-17s | %d\n",
        poses[i].inclination_deg, poses[i].azimuth_deg, r.frames, r.no_model, r.worst, r.worst_last2, r.worst_vector,
        r.installs, r.weak, r.fits, mwd::to_string(r.last), r.solution_stations);
    if (poses[i].inclination_deg >= 15.0) worst_ge15 = std::max(worst_ge15, r.worst);
    json models;
    for (const auto& [m, n] : r.models) models[mwd::to_string(m)] = n;
    wj.push_back({{"inclination_deg", poses[i].inclination_deg},
                  {"azimuth_deg", poses[i].azimuth_deg},
                  {"frames", r.frames},
                  {"frames_without_model", r.no_model},
                  {"worst_compensated_deg", r.worst},
                  {"worst_compensated_last_turns_deg", r.worst_last2},
                  {"worst_vector_only_deg", r.worst_vector},
                  {"vector_installed", r.installs},
                  {"vector_weak", r.weak},
                  {"fits_installed", r.fits},
                  {"models", models},
                  {"model_at_end", mwd::to_string(r.last)},
                  {"solution_stations", r.solution_stations}});
  }
  say("   (frames with no model are the calibration station's first sweep, before any solution)\n");
  say("   %-46s %7.4f deg  %s\n", "daemon: worst compensated frame, I >= 15", worst_ge15,
      check("1 FrameProcessor vector mode, worst compensated frame at I >= 15 (deg; the 0.5 bound)", worst_ge15,
            "<=", 0.5)
          .c_str());
  say("   (this machine: the slowest sweep-completing frame, a joint solve of up to %d stations, took %.2f ms)\n",
      config.vector.max_stations, slowest_sweep_ms);
  fig1["frame_processor"] = {
      {"stations", wj}, {"worst_compensated_ge15_deg", worst_ge15}, {"slowest_sweep_frame_ms", slowest_sweep_ms}};
}

// 1. One sweep at I 90, A 30: its fit, the bias carried to the other stations
// beside the seed polynomial, and the well through FrameProcessor.
void figure1(Figures& f) {
  const double bias_error = figure1_calibration_fit(f);
  mwd::SweepFit seed_fit;
  const std::vector<Sample> seed_samples = f.sim.rotate(kCalibration, 2, 12);
  const bool seed_ok = fit_seed_polynomial(f.calib, kCalibration.azimuth_deg, seed_fit);
  const mwd::TrigPolynomial* seed_poly = seed_ok ? &seed_fit.fit.polynomial : nullptr;
  const Carry c1 = carry(f.others, f.fit1.bias, f.true_bias, seed_poly);
  figure1_carried_table(c1);
  json fig1 = {{"fit", fit_json(f.fit1)}, {"bias_error_nt", bias_error}, {"carried", carry_json(c1)}};
  figure1_seed_polynomial(seed_ok, seed_fit, seed_samples, c1, fig1);
  figure1_frame_processor(f, fig1);
  f.doc["figure1"] = fig1;
}

// 2. Reference errors of WMM size, all four sign combinations, carried as in 1.
void figure2(Figures& f) {
  say("\n2. Reference errors of WMM size (150 nT, 0.22 deg), one sweep at I 90 A 30, carried as in 1\n");
  say("   dB(nT)  ddip  | bias found (nT)                 | weak | worst frame I>=15 | worst mean I>=15\n");
  say("   --------------+---------------------------------+------+-------------------+-----------------\n");
  double wmm_frame = 0.0, wmm_mean = 0.0;
  double same_frame = 0.0, same_mean = 0.0;  // (+,+) and (-,-) only
  json fig2 = json::array();
  for (const double db : {150.0, -150.0})
    for (const double ddip : {0.22, -0.22}) {
      const mwd::EarthField wrong{f.true_field.total + db, f.true_field.dip_deg + ddip};
      const mwd::VectorFit fit = mwd::fit_vector_model(f.calib_sweeps, wrong);
      const Carry c = carry(f.others, fit.bias, f.true_bias);
      say("   %+6.0f  %+5.2f | (%8.1f, %8.1f, %8.1f)    | %-4s | %10.4f        | %10.4f\n", db, ddip, fit.bias.x(),
          fit.bias.y(), fit.bias.z(), fit.weak ? "yes" : "no", c.frame_ge15, c.mean_ge15);
      wmm_frame = std::max(wmm_frame, c.frame_ge15);
      wmm_mean = std::max(wmm_mean, c.mean_ge15);
      if ((db > 0.0) == (ddip > 0.0)) {
        same_frame = std::max(same_frame, c.frame_ge15);
        same_mean = std::max(same_mean, c.mean_ge15);
      }
      fig2.push_back({{"total_error_nt", db},
                      {"dip_error_deg", ddip},
                      {"fit", fit_json(fit)},
                      {"worst_frame_ge15_deg", c.frame_ge15},
                      {"worst_mean_ge15_deg", c.mean_ge15}});
    }
  say("   %-46s %7.4f deg  %s  (prototype ~0.55)\n", "worst frame, I >= 15, worst combination", wmm_frame,
      check("2 WMM-size reference error: worst frame at I >= 15 (deg)", wmm_frame, "<=", 0.7).c_str());
  say("   %-46s %7.4f deg  %s  (prototype ~0.32)\n", "worst station mean, I >= 15, worst combination", wmm_mean,
      check("2 WMM-size reference error: worst station mean at I >= 15 (deg)", wmm_mean, "<=", 0.4).c_str());
  // The horizontal reference field B cos(dip) is what a single horizontal sweep
  // cannot tell from an axial bias: its error is 150 cos 60 -+ 50000 sin 60 * 0.22 deg,
  // about -91 nT for equal signs and +-241 nT for opposite signs.
  say("   info: equal signs only, (+,+) and (-,-): worst frame %.4f deg, worst mean %.4f deg"
      " (horizontal reference error ~91 nT; opposite signs ~241 nT)\n",
      same_frame, same_mean);
  f.doc["figure2_equal_signs_info"] = {{"worst_frame_ge15_deg", same_frame}, {"worst_mean_ge15_deg", same_mean}};

  // Information: a single horizontal sweep lets the axial bias absorb an error
  // of the horizontal reference field; a second station at another
  // inclination constrains it. Same stations, same frames.
  const std::vector<Sample> sixty_wmm = f.sim.rotate({60.0, 75.0}, 1, 33);
  const std::vector<mwd::VectorSweep> two{to_sweep(f.calib), to_sweep(sixty_wmm)};
  double jf = 0.0, jm = 0.0;
  for (const double db : {150.0, -150.0})
    for (const double ddip : {0.22, -0.22}) {
      const mwd::VectorFit fit = mwd::fit_vector_model(two, {f.true_field.total + db, f.true_field.dip_deg + ddip});
      const Carry c = carry(f.others, fit.bias, f.true_bias);
      jf = std::max(jf, c.frame_ge15);
      jm = std::max(jm, c.mean_ge15);
    }
  say("   info: the same errors with a joint solve of I 90 A 30 + I 60 A 75: worst frame %.4f deg, worst mean %.4f "
      "deg\n",
      jf, jm);
  f.doc["figure2_joint_info"] = {{"worst_frame_ge15_deg", jf}, {"worst_mean_ge15_deg", jm}};
  f.doc["figure2"] = fig2;
}

// 3. The no-go zone: a sweep at I 90, A 90 alone, then jointly with I 60, A 30.
void figure3(Figures& f) {
  say("\n3. No-go zone: one sweep at I 90, A 90 (horizontal east-west)\n");
  const std::vector<Sample> east = f.sim.rotate({90.0, 90.0}, 1, 31);
  const std::vector<mwd::VectorSweep> east_sweeps{to_sweep(east)};
  const mwd::VectorFit f90 = mwd::fit_vector_model(east_sweeps, f.true_field);
  print_fit_line("fit", f90, f.true_bias);
  say("   %-46s %-7s      %s\n", "weak flag at I 90 A 90", f90.weak ? "weak" : "NOT weak",
      check("3 I 90 A 90 flagged weak", f90.weak ? 1.0 : 0.0, "==", 1.0).c_str());
  say("   %-46s %9.0f nT  (prototype ~12000; ours is the largest over +-6 sigma of azimuth)\n",
      "axial (z) bias sigma at I 90 A 90", f90.bias_sigma.z());
  say("   %-46s %9.2f nT  (prototype ~6)\n", "axial (z) bias sigma at I 90 A 30", f.fit1.bias_sigma.z());
  const std::vector<Sample> sixty = f.sim.rotate({60.0, 30.0}, 1, 32);
  const std::vector<mwd::VectorSweep> joint_sweeps{to_sweep(east), to_sweep(sixty)};
  const mwd::VectorFit fj = mwd::fit_vector_model(joint_sweeps, f.true_field);
  say("   with a second sweep at I 60, A 30, solved jointly:\n");
  print_fit_line("joint fit", fj, f.true_bias);
  say("   %-46s %-7s      %s\n", "weak flag, joint", fj.weak ? "weak" : "not weak",
      check("3 I 90 A 90 + I 60 A 30 not weak", fj.weak ? 1.0 : 0.0, "==", 0.0).c_str());
  const Carry c3 = carry(f.others, fj.bias, f.true_bias);
  say("   %-46s %7.4f deg  %s\n", "carried worst frame vs truth, I >= 15", c3.frame_ge15,
      check("3 joint solve carried, worst frame at I >= 15 (deg)", c3.frame_ge15, "<=", 0.5).c_str());
  say("   %-46s %7.4f deg  (info)\n", "carried worst station mean, I >= 15", c3.mean_ge15);
  f.doc["figure3"] = {{"east_west", fit_json(f90)},
                      {"north_east_axial_sigma_nt", f.fit1.bias_sigma.z()},
                      {"joint", fit_json(fj)},
                      {"joint_carried", carry_json(c3)}};
}

// 4. The paper's experiment 2 (raw counts) against experiment 1's mean field.
void figure4(Figures& f, const std::string& data_dir) {
  say("\n4. The paper's experiment 2 (raw counts; reference: experiment 1's mean field 371.27, dip 70.23;\n"
      "   no reference azimuth)\n");
  std::string error;
  const std::vector<PaperRow> rows = load_paper(data_dir + "/paper/paper_table1.csv", error);
  std::vector<mwd::VectorSweep> exp(3);
  for (const PaperRow& r : rows)
    if (r.experiment == 1 || r.experiment == 2)
      exp[static_cast<std::size_t>(r.experiment)].frames.push_back({r.g, r.h});
  if (!error.empty() || exp[2].frames.empty()) {
    say("   cannot reproduce: %s\n", error.empty() ? "no experiment 2 rows" : error.c_str());
    check("4 paper experiment 2 loaded", 0.0, "==", 1.0);
    return;
  }
  const mwd::EarthField paper_field{371.27, 70.23};
  const std::vector<mwd::VectorSweep> s2{exp[2]};
  const mwd::VectorFit fit = mwd::fit_vector_model(s2, paper_field);
  const double az = fit.stations.empty() ? 0.0 : fit.stations[0].azimuth_deg;
  say("   %zu frames, status %s, weak %s, rms %.2f counts\n", exp[2].frames.size(), mwd::to_string(fit.status),
      fit.weak ? "yes" : "no", fit.residual_rms);
  const double issue_bias[3] = {28.9, 45.7, 17.9};
  const char* axis[3] = {"bx", "by", "bz"};
  for (int i = 0; i < 3; ++i)
    say("   %-46s %7.2f counts (issue %.1f)  %s\n", (std::string("bias ") + axis[i]).c_str(), fit.bias(i),
        issue_bias[i],
        check(std::string("4 paper exp. 2 ") + axis[i] + ", |found - issue| (counts)",
              std::abs(fit.bias(i) - issue_bias[i]), "<=", 0.5)
            .c_str());
  say("   %-46s %7.2f deg (issue 32.85, true 30)  %s\n", "station azimuth", az,
      check("4 paper exp. 2 azimuth, |found - 32.85| (deg)", std::abs(az - 32.85), "<=", 0.1).c_str());
  // Experiment 1 has no interference: its errors are the instrument's own.
  double exp1_raw = 0.0, exp2_vec = 0.0;
  for (const mwd::VectorFrame& fr : exp[1].frames)
    exp1_raw = std::max(exp1_raw, std::abs(angle_diff(mwd::compute_survey(fr.g, fr.h).azimuth_deg, 30.0)));
  for (const mwd::VectorFrame& fr : exp[2].frames)
    exp2_vec = std::max(exp2_vec, std::abs(angle_diff(mwd::vector_corrected_azimuth_deg(fr.g, fr.h, fit.bias), 30.0)));
  const std::vector<mwd::VectorSweep> s1{exp[1]};
  const mwd::VectorFit f1 = mwd::fit_vector_model(s1, paper_field);
  say("   experiment 1 (no interference) already reads up to %.2f deg off the true 30 frame by frame, and a\n"
      "   vector fit to it finds only (%.1f, %.1f, %.1f) counts (|b| %.1f of %.0f): its ~2 deg errors are the\n"
      "   lab instrument's own (sensor alignment and scale), not magnetic, so no hard-iron model removes them\n"
      "   (exp. 2 vector-corrected: worst frame %.2f deg off 30).\n",
      exp1_raw, f1.bias.x(), f1.bias.y(), f1.bias.z(), f1.bias.norm(), paper_field.total, exp2_vec);
  f.doc["figure4"] = {{"fit", fit_json(fit)},
                      {"issue_bias_counts", {28.9, 45.7, 17.9}},
                      {"issue_azimuth_deg", 32.85},
                      {"experiment1_raw_worst_deg", exp1_raw},
                      {"experiment1_fit", fit_json(f1)},
                      {"experiment2_vector_worst_deg", exp2_vec}};
}

// 5. Timing on this machine: the solve for 1 and 3 stations, and
// FrameProcessor::process per frame in vector and default mode.
void figure5(Figures& f) {
  say("\n5. Timing on this machine (measured, not asserted)\n");
  std::vector<mwd::VectorSweep> three{to_sweep(f.calib), to_sweep(f.others[5].samples), to_sweep(f.others[3].samples)};
  const std::vector<mwd::VectorSweep> one{three[0]};
  auto time_fit = [&](const std::vector<mwd::VectorSweep>& s) {
    std::vector<double> runs;
    for (int i = 0; i < 7; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const mwd::VectorFit fit = mwd::fit_vector_model(s, f.true_field);
      runs.push_back(ms_since(t0));
      if (!fit.ok()) say("   (solve failed: %s)\n", mwd::to_string(fit.status));
    }
    return median(runs);
  };
  const double t1 = time_fit(one), t3 = time_fit(three);
  say("   %-46s %8.2f ms  (median of 7, %d frames)\n", "fit_vector_model, 1 station", t1, kFramesPerRotation);
  say("   %-46s %8.2f ms  (median of 7, %d frames)\n", "fit_vector_model, 3 stations", t3, 3 * kFramesPerRotation);

  const std::vector<Sample> long_run = f.sim.rotate(kCalibration, 278, 55);  // 100080 frames
  mwd::ProcessorConfig vector_config;
  vector_config.reference_mode = mwd::ReferenceMode::vector;
  vector_config.reference_field = f.true_field;
  vector_config.station.window_frames = kFramesPerRotation;
  mwd::ProcessorConfig default_config;
  default_config.station.window_frames = kFramesPerRotation;
  const ProcessTiming tv = time_process(vector_config, long_run);
  const ProcessTiming td = time_process(default_config, long_run);
  say("   FrameProcessor::process over %zu frames at one station (%llu sweeps completed, one every ~%.0f frames):\n",
      long_run.size(), static_cast<unsigned long long>(tv.refits),
      static_cast<double>(long_run.size()) / static_cast<double>(std::max<std::uint64_t>(tv.refits, 1)));
  say("   %-31s %9s %8s %9s %14s %12s\n", "", "mean", "median", "p99.9", "sweep frame", "slowest");
  for (const auto& [label, t] : {std::pair<const char*, const ProcessTiming&>{"vector mode", tv},
                                 std::pair<const char*, const ProcessTiming&>{"default mode (fixed, no field)", td}})
    say("   %-31s %6.0f ns %5.0f ns %6.0f ns %11.1f us %9.1f us\n", label, t.mean_ns, t.median_ns, t.p999_ns,
        t.sweep_frame_us, t.worst_us);
  say("   (mean includes the sweep frames; 'sweep frame' is the mean cost of a frame completing a sweep:\n"
      "    the refit, plus in vector mode the 1-station solve; 'slowest' includes this machine's scheduling noise)\n");
  f.doc["figure5"] = {{"fit_1_station_ms", t1},
                      {"fit_3_stations_ms", t3},
                      {"process_vector_mean_ns", tv.mean_ns},
                      {"process_vector_median_ns", tv.median_ns},
                      {"process_vector_slowest_us", tv.worst_us},
                      {"process_default_mean_ns", td.mean_ns},
                      {"process_default_median_ns", td.median_ns},
                      {"process_default_slowest_us", td.worst_us},
                      {"process_vector_sweep_frame_us", tv.sweep_frame_us},
                      {"process_default_sweep_frame_us", td.sweep_frame_us},
                      {"process_vector_p999_ns", tv.p999_ns},
                      {"process_default_p999_ns", td.p999_ns},
                      {"frames", long_run.size()}};
}

// The last line (or the JSON document, with its targets): which targets were
// missed. Returns true when every target was met, that is when no line says FAIL.
bool report_targets(json& doc) {
  std::string missed;
  json targets = json::array();
  for (const Target& t : g_targets) {
    targets.push_back(
        {{"name", t.name}, {"measured", t.measured}, {"relation", t.relation}, {"bound", t.bound}, {"pass", t.pass}});
    if (!t.pass) {
      char buf[64];
      std::snprintf(buf, sizeof buf, " (%.4g, target %s %g)", t.measured, t.relation.c_str(), t.bound);
      missed += (missed.empty() ? "" : "; ") + t.name + buf;
    }
  }
  doc["targets"] = targets;
  doc["all_targets_met"] = missed.empty();
  if (g_text)
    std::printf("\n%s\n", missed.empty() ? "all targets met" : ("targets missed: " + missed).c_str());
  else
    std::printf("%s\n", doc.dump(2).c_str());
  return missed.empty();
}

}  // namespace

// Exit status: 0 when every target is met, 1 when any is missed (a FAIL line),
// 2 on a usage error.
int main(int argc, char** argv) {
  Options options;
  if (!parse_args(argc, argv, options)) return 2;
  g_text = !options.json;

  Figures f;
  print_heading(f);
  draw_other_stations(f);
  figure1(f);
  figure2(f);
  figure3(f);
  figure4(f, options.data_dir);
  figure5(f);
  if (f.sim.saturated) say("\nwarning: %zu simulated samples were clipped to the int16 range\n", f.sim.saturated);
  return report_targets(f.doc) ? 0 : 1;
}
