#include "results/run_printing.h"

#include <cstddef>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "results/scoring.h"

namespace ctxrl::results {

std::string ResultTable(const RunResult& result) {
  std::string out = absl::StrFormat("%s / %s / seed %d\n%10s", result.env(), result.method(),
                                    result.seed(), "step");
  if (result.evaluations_size() == 0) return out + "\n(no evaluations)\n";
  const Evaluation& first = result.evaluations(0);
  for (const SetEvaluation& set : first.sets()) {
    absl::StrAppendFormat(&out, " %10s", ContextSetName(set.set()));
  }
  out += "\n";
  // each set's AER per evaluation, by the set's position in the first evaluation
  std::vector<std::vector<double>> aer(static_cast<size_t>(first.sets_size()));
  for (const Evaluation& evaluation : result.evaluations()) {
    absl::StrAppendFormat(&out, "%10d", evaluation.step());
    for (int s = 0; s < evaluation.sets_size(); ++s) {
      const double value = SetAverageReturn(evaluation.sets(s));
      if (s < first.sets_size()) aer[static_cast<size_t>(s)].push_back(value);
      absl::StrAppendFormat(&out, " %10.2f", value);
    }
    out += "\n";
  }
  absl::StrAppendFormat(&out, "%10s", "score");
  for (const std::vector<double>& per_evaluation : aer) {
    absl::StrAppendFormat(&out, " %10.2f", RunScore(per_evaluation));
  }
  return out + "\n";
}

std::string EvaluationSummary(const Evaluation& evaluation) {
  std::string summary = absl::StrCat("@", evaluation.step());
  for (const SetEvaluation& set : evaluation.sets()) {
    absl::StrAppendFormat(&summary, " %s %.1f", ContextSetName(set.set()), SetAverageReturn(set));
  }
  return summary;
}

}  // namespace ctxrl::results
