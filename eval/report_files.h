// File: eval/report_files.h
//
// The files of a report (eval/report_rows.h): each table as CSV and, for a reader, as Markdown
// (eval/report_table.h), the warnings, and index.md (eval/report_index.h).
//
//   CTXRL_RETURN_IF_ERROR(WriteReport(report, "/tmp/out", sources));
#ifndef CTXRL_EVAL_REPORT_FILES_H_
#define CTXRL_EVAL_REPORT_FILES_H_

#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "eval/report_rows.h"

namespace ctxrl::eval {

// Where a report's runs came from, for index.md.
struct ReportSources {
  std::vector<std::string> results_dirs;
  int num_skipped = 0;  // files skipped there (the caller writes skipped.txt)
  // Further files the caller writes into the directory, and what each holds: linked from
  // index.md ("missing.txt", "the sweep's runs missing from the results").
  std::vector<std::pair<std::string, std::string>> extra_files;
};

// Writes, into the existing directory `out_dir`, atomically each:
//   aer.csv, aer.md, iqm.csv, iqm.md, poi.csv, poi.md, learning_curves.csv,
//   representation.csv, representation.md, tsne.csv, runs.csv (every run, its scores and the
//   tables and figures it entered), heatmap.csv, profiles.csv, diagnostics.csv,
//   warnings.txt (warnings, then evidence_warnings), index.md (eval/report_index.h).
// Each .md table has the runs' budget, settings and seeds on the line under its title.
// Errors as WriteFileAtomically.
absl::Status WriteReport(const Report& report, const std::string& out_dir);
absl::Status WriteReport(const Report& report, const std::string& out_dir,
                         const ReportSources& sources);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_REPORT_FILES_H_
