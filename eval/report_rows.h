// File: eval/report_rows.h
//
// What BuildReport (eval/report.h) computes: one struct per row of each table, and the Report
// that holds every table. WriteReport (eval/report_files.h) writes them.
#ifndef CTXRL_EVAL_REPORT_ROWS_H_
#define CTXRL_EVAL_REPORT_ROWS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "eval/report_config.h"
#include "eval/report_diagnostics.h"
#include "eval/report_heatmap.h"
#include "eval/report_profiles.h"
#include "eval/statistics.h"

namespace ctxrl::eval {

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

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_REPORT_ROWS_H_
