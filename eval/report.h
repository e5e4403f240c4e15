// File: eval/report.h
//
// The paper's tables from a set of complete runs (eval/results.proto), and their
// CSV / Markdown files. //eval:aggregate reads a results directory, calls BuildReport
// and WriteReport, then draws the figures from the CSV files (eval/plot_results.py).
//
//   * AER (Table 2): per env x method x context set, mean and standard deviation
//     (numpy's, ddof = 0, as the reference) over seeds of the raw run scores (max of
//     the last two evaluations), plus "all" = the mean over the three sets;
//   * IQM with 95% stratified-bootstrap CIs per set and method (Fig. 2), with median,
//     mean and optimality gap, over the [seeds, envs] matrix of normalised run scores;
//   * probability of improvement of every method over every other, per set, with CIs;
//   * learning curves: AER mean / std over seeds at every evaluation step;
//   * representation: linear-probe R^2 of z per run (mean / std per env x method; the
//     training set's samples of the run's last evaluation that has any) and
//     a t-SNE embedding of one run's z per env x method (Fig. 3);
//   * what produced them: each run's budget and settings from its config_text, the seeds per
//     env x method (eval/report_config.h), stated in index.md and under each table's title;
//   * per-context returns at the last evaluation (eval/report_heatmap.h), performance profiles
//     (eval/report_profiles.h) and the runs' training diagnostics (eval/report_diagnostics.h).
//
// The rows of each table and the Report are in eval/report_rows.h, WriteReport in
// eval/report_files.h; this header includes both.
//
//   CTXRL_ASSIGN_OR_RETURN(Report report, BuildReport(dir.runs(), ReportOptions{}));
//   CTXRL_RETURN_IF_ERROR(WriteReport(report, "/tmp/out"));
#ifndef CTXRL_EVAL_REPORT_H_
#define CTXRL_EVAL_REPORT_H_

#include <cstdint>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "eval/method_order.h"  // OrderMethods: the order of Report::methods
#include "eval/report_files.h"  // WriteReport
#include "eval/report_rows.h"   // Report and the rows of its tables
#include "eval/statistics.h"
#include "results/results.pb.h"

namespace ctxrl::eval {

struct ReportOptions {
  // Bootstrap settings for the IQM and POI intervals.
  BootstrapOptions bootstrap;
  // t-SNE is run on at most this many z samples per run (evenly strided); 0 skips it.
  int tsne_max_points = 3000;
  // t-SNE seed and threads (other t-SNE options are the defaults of TsneOptions).
  uint64_t tsne_seed = 0;
  int tsne_threads = 2;
  // Thresholds of the performance profiles, evenly spaced over [0, 1]; 0 skips them, else >= 2.
  int profile_thresholds = 101;
};

// Computes every table from `runs` (complete runs, e.g. ResultsDir::runs()).
// NotFound if an env has no normalisation bounds (the message names the known envs);
// InvalidArgument if `runs` is empty, a run has no evaluation of some set, a context
// has no episode returns, or representation samples are malformed — messages name the
// run (env, method, seed) and what is wrong — or options.profile_thresholds is negative or 1.
// A config_text that does not parse and malformed diagnostics are evidence_warnings, not
// errors: they change no score.
absl::StatusOr<Report> BuildReport(absl::Span<const results::RunResult> runs,
                                   const ReportOptions& options);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_REPORT_H_
