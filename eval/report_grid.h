// File: eval/report_grid.h
//
// The runs of a report, scored (results/scoring.h) and grouped by env x method: what every
// table of BuildReport (eval/report.h) reads.
//
//   CTXRL_ASSIGN_OR_RETURN(const RunGrid grid, ScoreRuns(runs));
//   for (const Cell& cell : Cells(grid)) { ... cell.runs ... }  // the tables' row order
#ifndef CTXRL_EVAL_REPORT_GRID_H_
#define CTXRL_EVAL_REPORT_GRID_H_

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "results/results.pb.h"

namespace ctxrl::eval {

// One run's AER and scores on the paper's context sets.
struct ScoredRun {
  int64_t seed = 0;
  // Per set, (step, AER) at each evaluation, by step.
  std::map<results::ContextSet, std::vector<std::pair<int64_t, double>>> aer_by_step;
  // Per set, the run score (results::RunScore over the AERs by step).
  std::map<results::ContextSet, double> score;
  const results::RunResult* run = nullptr;  // not owned
};

// The scored runs of each env x method that has any, each cell's runs by seed.
struct RunGrid {
  std::vector<std::string> envs;     // in KnownEnvs() order (eval/statistics.h)
  std::vector<std::string> methods;  // in OrderMethods order (eval/method_order.h)
  std::map<std::string, std::map<std::string, std::vector<ScoredRun>>> runs;  // [env][method]

  // The runs of (env, method); nullptr if it has none.
  const std::vector<ScoredRun>* Find(const std::string& env, const std::string& method) const;
};

// One env x method that has runs; a view into its RunGrid.
struct Cell {
  const std::string& env;
  const std::string& method;
  const std::vector<ScoredRun>& runs;  // by seed
};

// The cells that have runs: envs outer, methods inner, both in the grid's order (the order of
// every table's rows).
std::vector<Cell> Cells(const RunGrid& grid);

// The RunResults of a cell's runs, by seed.
std::vector<const results::RunResult*> RunsOf(const Cell& cell);

// Scores and groups `runs`, which must outlive the grid. NotFound if an env has no
// normalisation bounds (BoundsForEnv); InvalidArgument, naming the run, if a set evaluation has
// no contexts, a context has no episode returns, or a paper set has no evaluation. The first
// such run in `runs` gives the error.
absl::StatusOr<RunGrid> ScoreRuns(absl::Span<const results::RunResult> runs);

// "(env, method, seed N)": how error messages name a run.
std::string RunName(const results::RunResult& run);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_REPORT_GRID_H_
