// File: results/run_printing.h
//
// What a training run prints of its RunResult: the learning-curve table its callers print on
// stdout at the end (contextual/train_main.cc, the learning tests), and the one-line summary of
// an evaluation that rl::Train's progress log shows. The AERs and scores are results/scoring.h's,
// so a run prints the numbers its report will show. (//results:show prints a whole file with
// results/run_text.h instead.)
#ifndef CTXRL_RESULTS_RUN_PRINTING_H_
#define CTXRL_RESULTS_RUN_PRINTING_H_

#include <string>

#include "results/results.pb.h"

namespace ctxrl::results {

// "<env> / <method> / seed <N>", then one row per evaluation: the step, then the AER of each
// set in the order the first evaluation holds them (two decimals, columns 10 wide); the last
// row ("score") gives each of those sets' RunScore (the max of the last two evaluations). Ends
// in a newline; "(no evaluations)" without any.
// REQUIRES: every set of every evaluation can be scored (SetAverageReturn's precondition).
std::string ResultTable(const RunResult& result);

// "@<step>" then " <set> <AER>" for each set of `evaluation`, one decimal: "@1000 train 12.3
// eval_in 10.1 eval_out 4.0". REQUIRES: as ResultTable.
std::string EvaluationSummary(const Evaluation& evaluation);

}  // namespace ctxrl::results

#endif  // CTXRL_RESULTS_RUN_PRINTING_H_
