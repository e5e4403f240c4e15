#include "eval/report_table.h"

#include "gtest/gtest.h"

namespace ctxrl::eval {
namespace {

TEST(ReportTableTest, CsvQuotesCellsWithCommasQuotesOrNewlines) {
  ReportTable table({"env", "method", "note"});
  table.AddRow({"di", "a,b", "say \"hi\""});
  table.AddRow({"ode", "DMA*-SH [mask0.4]", "two\nlines"});
  EXPECT_EQ(table.Csv(),
            "env,method,note\n"
            "di,\"a,b\",\"say \"\"hi\"\"\"\n"
            "ode,DMA*-SH [mask0.4],\"two\nlines\"\n");
}

TEST(ReportTableTest, MarkdownHasARuleOfOneDefaultAlignedCellPerColumn) {
  ReportTable table({"Env", "R² (mean ± std)"});
  table.AddRow({"di", "0.500 ± 0.100"});
  table.AddRow({"ode", ""});
  EXPECT_EQ(table.Markdown(),
            "| Env | R² (mean ± std) |\n"
            "| --- | --- |\n"
            "| di | 0.500 ± 0.100 |\n"
            "| ode |  |\n");
}

TEST(ReportTableTest, MarkdownEscapesABarSoTheCellStaysWhole) {
  ReportTable table({"Method", "a|b"});
  table.AddRow({"x|y", "|"});
  EXPECT_EQ(table.Markdown(),
            "| Method | a\\|b |\n"
            "| --- | --- |\n"
            "| x\\|y | \\| |\n");
  // CSV needs no escape for it
  EXPECT_EQ(table.Csv(), "Method,a|b\nx|y,|\n");
}

TEST(ReportTableTest, TableWithoutRowsIsItsHeader) {
  const ReportTable table({"set", "method"});
  EXPECT_TRUE(table.rows().empty());
  EXPECT_EQ(table.Csv(), "set,method\n");
  EXPECT_EQ(table.Markdown(), "| set | method |\n| --- | --- |\n");
}

TEST(ReportTableTest, RowOfTheWrongWidthFailsNamingBothWidths) {
  ReportTable table({"env", "method", "mean"});
  EXPECT_DEATH(table.AddRow({"di", "DR"}), "a row of 2 cells in a table of 3 columns");
  EXPECT_DEATH(table.AddRow({"di", "DR", "1", "2"}), "a row of 4 cells in a table of 3 columns");
}

TEST(ReportTableTest, TableWithoutColumnsFails) {
  EXPECT_DEATH(ReportTable({}), "without columns");
}

}  // namespace
}  // namespace ctxrl::eval
