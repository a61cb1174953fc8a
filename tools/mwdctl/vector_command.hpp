// `mwdctl vector FILE.csv`: the vector interference model offline. Fits a
// tool-fixed magnetic bias (and each sweep's azimuth) to the rows of one or
// several rotation sweeps against a reference field, and shows every row's
// raw and vector-corrected azimuth.
#pragma once

#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/sensor_model.hpp"
#include "core/vector_model.hpp"
#include "tools/mwdctl/csv_table.hpp"

namespace mwd::tools {

struct SiteForReference {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_km = 0.0;
  std::optional<double> decimal_year;  // empty: today (UTC)
};

struct VectorOptions {
  std::string path;
  std::optional<EarthField> reference_field;  // --reference-field TOTAL,DIP
  std::optional<SiteForReference> site;       // --lat/--lon: WMM2025
  bool json = false;
  VectorModelLimits limits;
};

struct VectorRow {
  std::size_t line = 0;
  std::size_t station = 0;  // index into VectorReport::station_labels
  double azimuth_raw_deg = 0.0;
  double azimuth_corrected_deg = 0.0;
};

struct VectorReport {
  EarthField reference;
  std::string reference_source;             // "option" or "WMM2025 ..."
  std::vector<std::string> station_labels;  // empty label: the file has no station column
  VectorFit fit;
  std::vector<VectorRow> rows;
  std::vector<std::string> warnings;
};

// A refusal the user must act on: the fit could not be made.
class VectorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The reference at a site from the WMM2025 copy embedded at build time.
// Throws VectorError (with the model's reason) when it cannot be evaluated.
EarthField wmm_reference(const SiteForReference& site, std::vector<std::string>& warnings, std::string& source);

// Throws CsvError or VectorError.
VectorReport run_vector(const CsvTable& table, const VectorOptions& options);

void print_vector_text(std::ostream& out, const VectorReport& report);
void print_vector_json(std::ostream& out, const VectorReport& report);

// Parses argv after "vector"; returns the exit code.
int vector_main(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace mwd::tools
