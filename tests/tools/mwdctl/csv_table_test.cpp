#include "tools/mwdctl/csv_table.hpp"

#include <gtest/gtest.h>

namespace mwd::tools {
namespace {

TEST(CsvTable, SkipsCommentsAndBlankLinesAndKeepsLineNumbers) {
  const CsvTable t = CsvTable::parse("# comment\n\na, b ,c\r\n1,2,3\n# more\n4,5.5,-6e1\n", "x.csv");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_TRUE(t.has_column("b"));
  EXPECT_EQ(t.line_of(1), 6u);
  EXPECT_DOUBLE_EQ(t.number(1, "c"), -60.0);
  EXPECT_DOUBLE_EQ(t.number(1, "b"), 5.5);
}

TEST(CsvTable, ErrorsNameFileLineAndColumn) {
  const CsvTable t = CsvTable::parse("a,b\n1,zz\n2,nan\n3,4x\n", "f.csv");
  try {
    t.number(0, "b");
    FAIL();
  } catch (const CsvError& e) {
    EXPECT_STREQ(e.what(), "f.csv:2: column 'b': 'zz' is not a finite number");
  }
  EXPECT_THROW(t.number(1, "b"), CsvError);
  EXPECT_THROW(t.number(2, "b"), CsvError);
  EXPECT_THROW(t.number(0, "missing"), CsvError);
  EXPECT_THROW(CsvTable::parse("a,b\n1,2,3\n", "g.csv"), CsvError);
  EXPECT_THROW(CsvTable::parse("# only comments\n", "h.csv"), CsvError);
  EXPECT_THROW(CsvTable::parse("a,a\n1,2\n", "i.csv"), CsvError);
  EXPECT_THROW(CsvTable::read_file("/nonexistent/file.csv"), CsvError);
}

}  // namespace
}  // namespace mwd::tools
