#include "results/scoring.h"

#include <algorithm>
#include <vector>

#include "base/check.h"

namespace ctxrl::results {

std::string ContextSetName(ContextSet set) {
  switch (set) {
    case CONTEXT_SET_TRAIN:
      return "train";
    case CONTEXT_SET_EVAL_IN:
      return "eval_in";
    case CONTEXT_SET_EVAL_OUT:
      return "eval_out";
    default:
      return "unspecified";
  }
}

std::vector<ContextSet> PaperContextSets() {
  return {CONTEXT_SET_TRAIN, CONTEXT_SET_EVAL_IN, CONTEXT_SET_EVAL_OUT};
}

double AverageEpisodicReturn(absl::Span<const double> per_context_mean_returns) {
  CTXRL_CHECK(!per_context_mean_returns.empty()) << "AER of an empty context set";
  double sum = 0.0;
  for (double r : per_context_mean_returns) sum += r;
  return sum / static_cast<double>(per_context_mean_returns.size());
}

double RunScore(absl::Span<const double> aer_per_evaluation) {
  CTXRL_CHECK(!aer_per_evaluation.empty()) << "run score of a run with no evaluation";
  const size_t n = aer_per_evaluation.size();
  if (n == 1) return aer_per_evaluation[0];
  return std::max(aer_per_evaluation[n - 2], aer_per_evaluation[n - 1]);
}

double ContextMeanReturn(const ContextReturns& context) {
  if (context.episode_returns_size() == 0 && context.num_episodes() > 0) {
    return context.mean_return();  // compacted
  }
  CTXRL_CHECK(context.episode_returns_size() > 0)
      << "context " << context.context_index() << " has no episode returns";
  double sum = 0.0;
  for (double r : context.episode_returns()) sum += r;
  return sum / static_cast<double>(context.episode_returns_size());
}

double SetAverageReturn(const SetEvaluation& set) {
  std::vector<double> means;
  means.reserve(static_cast<size_t>(set.contexts_size()));
  for (const ContextReturns& context : set.contexts()) means.push_back(ContextMeanReturn(context));
  return AverageEpisodicReturn(means);
}

}  // namespace ctxrl::results
