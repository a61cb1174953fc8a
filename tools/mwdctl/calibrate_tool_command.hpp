// `mwdctl calibrate-tool`: a tool's sensor calibration from a calibration-stand
// run, written as a calibration file (docs/calibration.md), and
// `mwdctl calibrate-tool apply CAL RAW.csv` to check one against data.
#pragma once

#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/stand_fit.hpp"
#include "core/tool_calibration.hpp"
#include "tools/mwdctl/csv_table.hpp"

namespace mwd::tools {

// A refusal the user must act on (exit 4, as `mwdctl fit`'s).
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StandOptions {
  std::string path;
  std::string output;
  std::string serial;
  StandReference reference;  // --reference-field, --gravity
  bool have_reference = false;
  std::optional<double> declination_deg;   // the stand's azimuths are true when given
  std::optional<int> order;                // default: distinct temperatures − 1, at most 1
  std::optional<double> reference_temp_c;  // default: the mean temperature of the positions
  std::string made_utc;                    // default: now
  std::string valid_until;                 // default: 180 days after made
  // --tumble: no known attitudes (the inc/azi/tf columns are not read), only
  // magnitude and dip (core/tumble_fit.hpp); every row is a reading.
  bool tumble = false;
  // Acceptance: a position whose residual exceeds one of these fails the run.
  double max_gravity_residual_g = 0.003;
  double max_field_residual_nt = 150.0;
  double max_dip_residual_deg = 0.2;
};

// One stand position after repeats are averaged: its rows in the CSV.
struct StandRow {
  StandPosition position;
  std::vector<std::size_t> lines;
};

// The readings at which the raw counts are taken to saturate (int16 links).
inline constexpr double kSaturationCounts = 32767.0;
// Rows within this of a temperature are at that temperature.
inline constexpr double kSameTemperatureC = 2.0;
// At least this many positions at each temperature.
inline constexpr int kMinPositionsPerTemperature = 12;

// Reads the stand CSV: positions, repeats averaged (notes say which rows).
// Throws CsvError (a missing column, a bad number) or CalibrationError
// (saturated readings), naming the row.
std::vector<StandRow> read_stand_rows(const CsvTable& table, const StandOptions& options,
                                      std::vector<std::string>& notes);

struct StandResult {
  std::vector<StandRow> rows;
  std::vector<double> temperatures;  // the distinct ones (cluster means)
  int order = 0;
  StandFit fit;
  ToolCalibration calibration;
  std::vector<std::string> notes;
};

// The whole run: throws CsvError or CalibrationError.
StandResult run_stand_calibration(const CsvTable& table, const StandOptions& options);

// A vendor's calibration in the forward form raw = A(T)·v + c(T)
// (docs/calibration.md, "Importing a vendor's calibration"), turned into a
// calibration; `max_error` receives the largest ‖K·A − I‖ of the inversion
// over the range. Throws daemon::ConfigError naming the key, or
// CalibrationError when A cannot be inverted or the result is not sound.
ToolCalibration import_forward_calibration(const std::string& text, const std::string& name, std::optional<int> order,
                                           double& max_error);

int calibrate_tool_main(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace mwd::tools
