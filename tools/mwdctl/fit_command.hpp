// `mwdctl fit FILE.csv`: fits the seed's error polynomial to rows of a sweep,
// each row one sample, as the paper does, and reports a Table 2/Table 3 view.
#pragma once

#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/trig_polynomial.hpp"
#include "tools/mwdctl/csv_table.hpp"

namespace mwd::tools {

enum class AngleSource { toolface, limb, azimuth };
enum class AzimuthSource { computed, column };

struct FitOptions {
  std::string path;
  std::optional<double> reference_azimuth_deg;
  int order = 3;
  AngleSource angle = AngleSource::toolface;
  AzimuthSource azimuth = AzimuthSource::computed;
  bool json = false;
  TrigFitLimits limits;
};

struct FitRow {
  std::size_t line = 0;
  double angle_deg = 0.0;
  double alpha_raw_deg = 0.0;
  double reference_deg = 0.0;
  double delta_deg = 0.0;        // reference - alpha'
  double delta_fit_deg = 0.0;    // delta(phi)
  double alpha_corr_deg = 0.0;   // alpha'' = alpha' + delta(phi)
  double delta_after_deg = 0.0;  // reference - alpha''
};

struct ResidualStats {
  double max_abs_deg = 0.0;
  double rms_deg = 0.0;
};

struct FitGroup {
  std::optional<long> experiment;
  double reference_azimuth_deg = 0.0;
  std::string reference_source;  // "option", "column" or "sweep-mean"
  TrigFit fit;
  std::vector<FitRow> rows;
  ResidualStats before, after;
};

// A refusal the user must act on: bad input or a design the fit cannot determine.
class FitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws CsvError or FitError.
std::vector<FitGroup> run_fit(const CsvTable& table, const FitOptions& options);

void print_fit_text(std::ostream& out, const std::vector<FitGroup>& groups, const FitOptions& options);
void print_fit_json(std::ostream& out, const std::vector<FitGroup>& groups, const FitOptions& options);

// Parses argv after "fit"; returns the exit code.
int fit_main(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace mwd::tools
