// File: eval/report_diagnostics.h
//
// The training diagnostics of a report's runs (RunResult.diagnostics, results.TrainingDiagnostics:
// what the agent's update computed every SacConfig.diagnostics_every updates; docs/experiments.md,
// "Training diagnostics") in one long table, for the loss and alpha curves of the report's
// figures. Results written before diagnostics existed have none and are counted, not failed.
//
//   absl::StatusOr<bool> has = ReadDiagnostics(run, series);
//   WriteFileAtomically(out + "/diagnostics.csv", DiagnosticsCsv(series));
#ifndef CTXRL_EVAL_REPORT_DIAGNOSTICS_H_
#define CTXRL_EVAL_REPORT_DIAGNOSTICS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "results/results.pb.h"

namespace ctxrl::eval {

// One run's diagnostics.
struct DiagnosticsSeries {
  std::string env, method;
  int64_t seed = 0;
  std::vector<std::string> names;  // the scalars ("critic_loss", "alpha", ...)
  std::vector<int64_t> updates;    // the update after which each row was taken
  std::vector<double> values;      // row-major [updates, names]; NaN where not measured
};

// Appends `run`'s diagnostics to `series`: true if it has any, false (nothing appended) if it has
// none (no names or no rows). InvalidArgument, naming the run, when values does not hold
// updates x names entries.
absl::StatusOr<bool> ReadDiagnostics(const results::RunResult& run,
                                     std::vector<DiagnosticsSeries>& series);

// diagnostics.csv: env,method,seed,update,name,value, one line per value, runs in `series` order.
std::string DiagnosticsCsv(const std::vector<DiagnosticsSeries>& series);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_REPORT_DIAGNOSTICS_H_
