// The seed paper's Table 1 (data/paper/paper_table1.csv): six-axis readings
// in raw counts during two rotation sweeps, one row per rotary-table angle.
// Read with mwdctl's CSV reader (csv_table.hpp), so the file's comments,
// header and numbers follow the same rules as every file mwdctl fit and
// mwdctl vector read; the tests and the vector figures take their rows here.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "tools/mwdctl/csv_table.hpp"

namespace mwd::tools {

struct PaperTable1Row {
  std::size_t line = 0;  // in the file, for messages
  int experiment = 0;
  double limb_deg = 0.0;       // rotation (toolface) angle of the rotary table
  Eigen::Vector3d g, h;        // raw counts
  double alpha_deg = 0.0;      // true (set) azimuth
  double alpha_raw_deg = 0.0;  // azimuth as printed in the paper
};

// Throws CsvError naming the file, line and column: unreadable, a column
// missing, a field that is not a number, an experiment that is not whole.
std::vector<PaperTable1Row> read_paper_table1(const CsvTable& table);
std::vector<PaperTable1Row> read_paper_table1(const std::string& path);

}  // namespace mwd::tools
