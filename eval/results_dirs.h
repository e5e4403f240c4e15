// File: eval/results_dirs.h
//
// The complete runs of several results directories read as one (//eval:aggregate
// --results=DIR1,DIR2): each directory is listed by results::ResultsDir, and a run found in two
// of them (same env, method and seed) is taken once if the two files hold the same run, and is an
// error naming both files if they do not (two runs of one seed cannot both be in a table).
//
//   CTXRL_ASSIGN_OR_RETURN(ResultsDirs dirs, ReadResultsDirs({"/runs/a", "/runs/b"}));
//   CTXRL_ASSIGN_OR_RETURN(Report report, BuildReport(dirs.runs, ReportOptions{}));
#ifndef CTXRL_EVAL_RESULTS_DIRS_H_
#define CTXRL_EVAL_RESULTS_DIRS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "results/results.pb.h"

namespace ctxrl::eval {

struct ResultsDirs {
  std::vector<std::string> dirs;  // as given
  // The complete runs of all of them, sorted by (env, method, seed), each once, with the file
  // it was read from (the first directory's, for a run two directories hold alike).
  std::vector<results::RunResult> runs;
  std::vector<std::string> run_paths;
  // Every directory's skipped files (ResultsDir::SkippedReport lines), then one line per run
  // a later directory holds alike ("skipped <path>: identical: the same run as '<path>', counted
  // once"); the counts of each.
  std::string skipped_report;
  int num_skipped = 0;
  int num_identical = 0;
};

// Reads every directory of `dirs` (REQUIRES: non-empty) with results::ResultsDir::Open.
// Errors: Open's (NotFound / PermissionDenied naming the directory); InvalidArgument when one
// directory is given twice, or when two directories hold different runs of one (env, method,
// seed): "run (di, DR, seed 0) is in both '<path 1>' and '<path 2>', and they differ; ...".
absl::StatusOr<ResultsDirs> ReadResultsDirs(const std::vector<std::string>& dirs);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_RESULTS_DIRS_H_
