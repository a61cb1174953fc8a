#include "tools/mwdctl/paper_table1.hpp"

#include <cmath>

namespace mwd::tools {

std::vector<PaperTable1Row> read_paper_table1(const CsvTable& t) {
  for (const char* c : {"experiment", "limb_deg", "gx", "gy", "gz", "hx", "hy", "hz", "alpha_deg", "alpha_raw_deg"})
    if (!t.has_column(c)) throw CsvError(t.source() + ": missing column '" + c + "' (not the paper's Table 1)");
  std::vector<PaperTable1Row> rows;
  rows.reserve(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    PaperTable1Row row;
    row.line = t.line_of(r);
    const double experiment = t.number(r, "experiment");
    if (experiment != std::floor(experiment) || std::abs(experiment) > 1e6)
      throw CsvError(t.source() + ":" + std::to_string(row.line) + ": column 'experiment' must be a whole number");
    row.experiment = static_cast<int>(experiment);
    row.limb_deg = t.number(r, "limb_deg");
    row.g = {t.number(r, "gx"), t.number(r, "gy"), t.number(r, "gz")};
    row.h = {t.number(r, "hx"), t.number(r, "hy"), t.number(r, "hz")};
    row.alpha_deg = t.number(r, "alpha_deg");
    row.alpha_raw_deg = t.number(r, "alpha_raw_deg");
    rows.push_back(row);
  }
  return rows;
}

std::vector<PaperTable1Row> read_paper_table1(const std::string& path) {
  return read_paper_table1(CsvTable::read_file(path));
}

}  // namespace mwd::tools
