// File: results/scoring.h
//
// How a RunResult is scored (paper §5.1, docs/protocol.md): the average episodic return (AER)
// of a context set at one evaluation is the mean over its contexts of each context's mean
// episode return, and a run's score on a set is the maximum of its AER over the last two
// evaluations (the reference's rule). The trainer's result table and eval's reports both use
// these, so a run prints the numbers its report will show.
#ifndef CTXRL_RESULTS_SCORING_H_
#define CTXRL_RESULTS_SCORING_H_

#include <string>
#include <vector>

#include "absl/types/span.h"
#include "results/results.pb.h"

namespace ctxrl::results {

// "train", "eval_in", "eval_out" (and "unspecified").
std::string ContextSetName(ContextSet set);

// The three sets in the paper's order.
std::vector<ContextSet> PaperContextSets();

// The AER: the mean of `per_context_mean_returns` [num_contexts]. REQUIRES: non-empty.
double AverageEpisodicReturn(absl::Span<const double> per_context_mean_returns);

// The maximum of the last two entries of `aer_per_evaluation` [num_evaluations] (evaluation
// order; one evaluation: that one). REQUIRES: non-empty.
double RunScore(absl::Span<const double> aer_per_evaluation);

// The mean of a context's episode returns (its mean_return when compacted).
// REQUIRES: at least one return, or num_episodes > 0.
double ContextMeanReturn(const ContextReturns& context);

// The AER of `set` (AverageEpisodicReturn of its ContextMeanReturns).
// REQUIRES: at least one context, each with at least one return (or compacted).
double SetAverageReturn(const SetEvaluation& set);

}  // namespace ctxrl::results

#endif  // CTXRL_RESULTS_SCORING_H_
