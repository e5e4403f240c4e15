// File: results/run_text.h
//
// A RunResult (results/results.proto) as a person reads it, for //results:show: who ran what,
// whether it finished, the config it resolved to, and the AER of each context set at each
// evaluation with the run score, computed by results/scoring.h as the trainer's table and the
// reports compute them.
//
//   CTXRL_ASSIGN_OR_RETURN(RunResult run, ReadRunResult(path));
//   std::cout << RunResultText(run);
#ifndef CTXRL_RESULTS_RUN_TEXT_H_
#define CTXRL_RESULTS_RUN_TEXT_H_

#include <string>

#include "results/results.pb.h"

namespace ctxrl::results {

// Three parts, each ending in a newline:
//   the header: env, method, seed, complete (or why not), commit and version, wall time, what
//     the run holds (evaluations, learning-curve points, z samples), and the provenance when
//     the reproduction ledger attached one;
//   "config", then the resolved config text indented by two spaces;
//   the AER table: one row per evaluation ("step", in vector steps), one column per context set
//     that any evaluation holds (paper order), each cell that set's AER (SetAverageReturn) with
//     two decimals; then a "score" row, each set's RunScore over the evaluations that hold it.
// A cell is "-" where an evaluation lacks the set or the set cannot be scored (no contexts, or
// a context without returns), so any parseable file prints.
std::string RunResultText(const RunResult& result);

}  // namespace ctxrl::results

#endif  // CTXRL_RESULTS_RUN_TEXT_H_
