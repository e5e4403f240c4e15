#include "eval/report_table.h"

#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "base/check.h"
#include "eval/report_csv.h"

namespace ctxrl::eval {
namespace {

std::string CsvLine(const std::vector<std::string>& cells) {
  std::string line;
  for (size_t i = 0; i < cells.size(); ++i) {
    absl::StrAppend(&line, i == 0 ? "" : ",", CsvField(cells[i]));
  }
  return line + "\n";
}

// a bare '|' would end the cell early; GitHub's tables read "\|" as the character
std::string MarkdownLine(const std::vector<std::string>& cells) {
  std::vector<std::string> escaped;
  for (const std::string& cell : cells) {
    escaped.push_back(absl::StrReplaceAll(cell, {{"|", "\\|"}}));
  }
  return absl::StrCat("| ", absl::StrJoin(escaped, " | "), " |\n");
}

}  // namespace

ReportTable::ReportTable(std::vector<std::string> header) : header_(std::move(header)) {
  CTXRL_CHECK(!header_.empty()) << "a report table without columns";
}

void ReportTable::AddRow(std::vector<std::string> cells) {
  CTXRL_CHECK_EQ(cells.size(), header_.size())
      << "ReportTable::AddRow: a row of " << cells.size() << " cells in a table of "
      << header_.size() << " columns (" << absl::StrJoin(header_, ", ") << ")";
  rows_.push_back(std::move(cells));
}

std::string ReportTable::Csv() const {
  std::string csv = CsvLine(header_);
  for (const std::vector<std::string>& row : rows_) csv += CsvLine(row);
  return csv;
}

std::string ReportTable::Markdown() const {
  std::string md =
      MarkdownLine(header_) + MarkdownLine(std::vector<std::string>(header_.size(), "---"));
  for (const std::vector<std::string>& row : rows_) md += MarkdownLine(row);
  return md;
}

}  // namespace ctxrl::eval
