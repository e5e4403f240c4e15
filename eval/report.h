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
//   CTXRL_ASSIGN_OR_RETURN(Report report, BuildReport(dir.runs(), ReportOptions{}));
//   CTXRL_RETURN_IF_ERROR(WriteReport(report, "/tmp/out"));
#ifndef CTXRL_EVAL_REPORT_H_
#define CTXRL_EVAL_REPORT_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "eval/method_order.h"  // OrderMethods: the order of Report::methods
#include "eval/report_config.h"
#include "eval/report_diagnostics.h"
#include "eval/report_heatmap.h"
#include "eval/report_profiles.h"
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

// One cell of Table 2.
struct AerRow {
  std::string env, method, set;  // set: ContextSetName or "all"
  double mean = 0.0;
  double std = 0.0;  // population standard deviation over seeds (ddof = 0)
  int num_seeds = 0;
};

struct IqmRow {
  std::string set, method;
  IntervalEstimate iqm;
  double median = 0.0;
  double mean = 0.0;
  double optimality_gap = 0.0;
  int num_runs = 0;  // rows of the score matrix (seeds)
  int num_envs = 0;  // columns (tasks)
};

// P(method_x > method_y) on one set.
struct PoiRow {
  std::string set, method_x, method_y;
  IntervalEstimate poi;
};

// AER of one (env, method, set) at one evaluation step, over seeds.
struct CurveRow {
  std::string env, method, set;
  int64_t step = 0;
  double mean = 0.0;
  double std = 0.0;
  int num_seeds = 0;
};

// Linear-probe R^2 from z to the true context, over the runs that carry z samples.
struct ProbeRow {
  std::string env, method;
  double r2_mean = 0.0;
  double r2_std = 0.0;
  int num_runs = 0;
  // The true context's dimensions and each one's R^2, averaged over the runs (r2_mean is
  // their average): which factor z encodes, e.g. cartpole's action factor but not its length.
  std::vector<std::string> context_names;
  std::vector<double> r2_per_context;
};

// One t-SNE point of one run's z.
struct TsnePoint {
  std::string env, method;
  int64_t seed = 0;
  double x = 0.0;
  double y = 0.0;
  int context_index = 0;
};

// One run and the tables it entered: all of them enter Table 2 and the learning curves; IQM
// and POI take the envs every method has runs on, and the lowest seeds so that every env has
// as many; the representation tables take the runs with z samples.
struct UsedRun {
  std::string env, method;
  int64_t seed = 0;
  double score_train = 0, score_eval_in = 0, score_eval_out = 0;  // raw run scores
  bool in_iqm_poi = false;
  bool in_representation = false;
};

struct Report {
  std::vector<std::string> envs;     // in KnownEnvs() order
  std::vector<std::string> methods;  // in OrderMethods order
  std::vector<AerRow> aer;
  std::vector<IqmRow> iqm;
  std::vector<PoiRow> poi;
  std::vector<CurveRow> curves;
  std::vector<ProbeRow> probes;
  std::vector<TsnePoint> tsne;
  std::vector<UsedRun> runs;  // env, method, seed order
  // Things the reader should know (an env left out of the IQM because a method has no
  // run on it, seeds truncated to make the score matrix rectangular, ...).
  std::vector<std::string> warnings;

  // Budgets, settings and seeds of the runs, read from their config_text.
  ReportSetup setup;
  // Per-context mean returns at the last evaluation, per env x method (heatmap.csv).
  std::vector<HeatmapRow> heatmap;
  // Performance profiles per set and method over the IQM's score matrices (profiles.csv).
  std::vector<ProfileRow> profiles;
  // The training diagnostics of the runs that have them (diagnostics.csv), and how many have
  // none.
  std::vector<DiagnosticsSeries> diagnostics;
  int runs_without_diagnostics = 0;
  // What the numbers rest on: an IQM / POI over fewer than 3 seeds per env, runs of one env
  // that differ in budget or of one env x method in configuration, configs that do not parse,
  // malformed diagnostics. Kept apart from `warnings`, which other reports copy beside checks
  // of their own (eval/reproduction states seeds and configs itself); WriteReport writes both.
  std::vector<std::string> evidence_warnings;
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

#endif  // CTXRL_EVAL_REPORT_H_
