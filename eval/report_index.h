// File: eval/report_index.h
//
// A report's index.md: what the report is of (its runs and where they were read), the budget,
// configuration and seeds that produced it (eval/report_config.h), its warnings, and a link to
// every table with one line on what it shows. The figures' section is left between two markers
// for eval/plot_results.py, which fills it with the figures it drew, so that the index links
// only files that exist whether or not figures are drawn.
#ifndef CTXRL_EVAL_REPORT_INDEX_H_
#define CTXRL_EVAL_REPORT_INDEX_H_

#include <string>
#include <vector>

#include "eval/report_config.h"

namespace ctxrl::eval {

// The figures section's markers (HTML comments, invisible when the Markdown is rendered).
inline constexpr char kFiguresBegin[] = "<!-- figures: eval/plot_results.py writes this list -->";
inline constexpr char kFiguresEnd[] = "<!-- end of figures -->";

// One file of the report and what it shows.
struct IndexEntry {
  std::string file;         // "aer.md", relative to the report directory
  std::string csv;          // its CSV twin ("aer.csv"), or ""
  std::string description;  // one line
};

struct IndexContents {
  std::string title;  // "# ..." is added
  // Where the runs were read (empty: not said) and how many files were skipped there.
  std::vector<std::string> results_dirs;
  int num_skipped = 0;
  const ReportSetup* setup = nullptr;  // REQUIRES: set
  std::vector<std::string> warnings;
  std::vector<IndexEntry> tables;
  // Runs with and without training diagnostics (older results have none).
  int runs_with_diagnostics = 0;
  int runs_without_diagnostics = 0;
};

// Which of WriteReport's tables hold rows, for their lines in the index.
struct TablesFilled {
  bool iqm = true;  // and poi
  bool representation = true;
  bool tsne = true;
  bool profiles = true;
  bool diagnostics = true;
};

// WriteReport's files (eval/report.h), each with one line on what it shows, saying why when it
// is empty.
std::vector<IndexEntry> ReportTables(const TablesFilled& filled);

// The Markdown of index.md.
std::string IndexMarkdown(const IndexContents& contents);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_REPORT_INDEX_H_
