#include "tools/mwdctl/paper_table1.hpp"

#include <gtest/gtest.h>

#include <string>

namespace mwd::tools {
namespace {

const std::string kTable1 = MWD_DATA_DIR "/paper/paper_table1.csv";

TEST(PaperTable1, ReadsBothSweepsOfTheFile) {
  const std::vector<PaperTable1Row> rows = read_paper_table1(kTable1);
  ASSERT_EQ(rows.size(), 24u);
  int per_experiment[3] = {0, 0, 0};
  for (const PaperTable1Row& r : rows) {
    ASSERT_TRUE(r.experiment == 1 || r.experiment == 2) << "line " << r.line;
    ++per_experiment[r.experiment];
  }
  EXPECT_EQ(per_experiment[1], 12);
  EXPECT_EQ(per_experiment[2], 12);
  // The first data row: 1,0,-805,-18,0,-349,-72,109,30,30.5 after four lines of comments and header.
  const PaperTable1Row& first = rows.front();
  EXPECT_EQ(first.line, 5u);
  EXPECT_EQ(first.experiment, 1);
  EXPECT_EQ(first.limb_deg, 0.0);
  EXPECT_EQ(first.g, Eigen::Vector3d(-805, -18, 0));
  EXPECT_EQ(first.h, Eigen::Vector3d(-349, -72, 109));
  EXPECT_EQ(first.alpha_deg, 30.0);
  EXPECT_EQ(first.alpha_raw_deg, 30.5);
}

TEST(PaperTable1, RefusesATableWithoutItsColumnsOrWithAFractionalExperiment) {
  const std::string header = "experiment,limb_deg,gx,gy,gz,hx,hy,hz,alpha_deg,alpha_raw_deg\n";
  EXPECT_EQ(read_paper_table1(CsvTable::parse(header + "2,30,1,2,3,4,5,6,30,31\n", "t.csv")).size(), 1u);
  try {
    read_paper_table1(CsvTable::parse("experiment,gx,gy,gz,hx,hy,hz\n1,1,2,3,4,5,6\n", "short.csv"));
    FAIL() << "a table without limb_deg was read";
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find("short.csv: missing column 'limb_deg'"), std::string::npos) << e.what();
  }
  try {
    read_paper_table1(CsvTable::parse(header + "1.5,30,1,2,3,4,5,6,30,31\n", "half.csv"));
    FAIL() << "experiment 1.5 was read";
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find("half.csv:2: column 'experiment'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_paper_table1(std::string("/nonexistent/paper_table1.csv")), CsvError);
}

}  // namespace
}  // namespace mwd::tools
