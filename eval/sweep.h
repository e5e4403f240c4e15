// File: eval/sweep.h
//
// Experiment grids (eval/sweep.proto; docs/experiments.md, "sweeps"): parsing with errors that
// name the line of a bad entry, and the plan of runs a sweep stands for — one per env × method
// × seed × variant, each with the RunConfig //rl:train will resolve for it.
//
//   CTXRL_ASSIGN_OR_RETURN(Sweep sweep, ParseSweep(text));
//   CTXRL_ASSIGN_OR_RETURN(std::vector<PlannedRun> runs, PlanSweep(sweep));
#ifndef CTXRL_EVAL_SWEEP_H_
#define CTXRL_EVAL_SWEEP_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "contextual/run_config.pb.h"
#include "eval/sweep.pb.h"
#include "results/results.pb.h"

namespace ctxrl::eval {

// One run of a sweep.
struct PlannedRun {
  std::string env;
  std::string method;  // registry name
  // RunResult.method: the paper's name, with " [variant]" for a named variant ("DMA*-SH",
  // "DMA*-SH [mask 0.4]").
  std::string label;
  int64_t seed = 0;
  // What the run changes of its method's preset (the sweep's common part, the budget, the
  // variant): //rl:train's --config.
  contextual::RunConfig overrides;
  // The preset with the overrides applied: the config the run's result will record.
  contextual::RunConfig config;
};

// The reference code's training budget of `env` in vector steps: 500 000 for walker2d and hopper,
// 200 000 for ball_in_cup, walker, reacher_easy, reacher_hard and cheetah_run, 100 000 (the
// paper's, and the presets' default) for the others (docs/protocol.md). A sweep with
// reference_budgets gives each run this budget.
int64_t ReferenceTotalSteps(absl::string_view env);

// Parses and validates a sweep. InvalidArgument naming the line (and column) of the first
// problem: malformed text or an unknown field; an unknown env or method (listing the known
// ones); a negative or repeated seed; an empty envs, methods or seeds list; two variants of one
// name; a variant whose config does not validate (naming its field).
absl::StatusOr<Sweep> ParseSweep(absl::string_view text);

// The runs of `sweep`, env-major then method, seed, variant. Errors as ParseSweep's for a
// sweep built in code.
absl::StatusOr<std::vector<PlannedRun>> PlanSweep(const Sweep& sweep);

// The runs of `planned` that have no result among `complete` (matched by env, label and seed),
// in plan order.
std::vector<PlannedRun> MissingRuns(const std::vector<PlannedRun>& planned,
                                    const std::vector<results::RunResult>& complete);

// "3 of 12 runs of the sweep are missing:" and a line per run ("  di / DR / seed 1"); "all N
// runs of the sweep are here" when none is.
std::string MissingRunsReport(const std::vector<PlannedRun>& missing, size_t planned);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_SWEEP_H_
