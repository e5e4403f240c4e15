// File: eval/report_table.h
//
// One table of the report: a header and rows of text cells, written as a CSV file or as a
// Markdown table. The caller formats each cell (CsvNumber for a CSV number, "%.3f" for a
// Markdown one); the table only lays the cells out.
//
//   ReportTable table({"env", "method", "mean"});
//   table.AddRow({"di", "DR", CsvNumber(16.9)});
//   CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path, table.Csv()));
#ifndef CTXRL_EVAL_REPORT_TABLE_H_
#define CTXRL_EVAL_REPORT_TABLE_H_

#include <string>
#include <vector>

namespace ctxrl::eval {

class ReportTable {
 public:
  // REQUIRES: `header` has at least one column.
  explicit ReportTable(std::vector<std::string> header);

  // Appends a row. REQUIRES: `cells` has as many cells as the header has columns (the check
  // failure names both widths).
  void AddRow(std::vector<std::string> cells);

  const std::vector<std::string>& header() const { return header_; }
  const std::vector<std::vector<std::string>>& rows() const { return rows_; }

  // The header line, then one line per row: each cell as CsvField quotes it (eval/report_csv.h),
  // comma-separated, each line ending in "\n". A table without rows is its header line.
  std::string Csv() const;

  // The header row, its "| --- |" rule (one per column: the renderer's default alignment),
  // then one "| a | b |" line per row, each line ending in "\n". A '|' in a cell is written
  // "\|", so that it stays in its cell.
  std::string Markdown() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_REPORT_TABLE_H_
