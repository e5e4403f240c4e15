#include "eval/report_grid.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/types/span.h"
#include "base/status_macros.h"
#include "eval/method_order.h"
#include "eval/statistics.h"
#include "results/results.pb.h"
#include "results/scoring.h"

namespace ctxrl::eval {
namespace {

using results::AverageEpisodicReturn;
using results::ContextSetName;
using results::PaperContextSets;
using results::RunScore;

absl::StatusOr<ScoredRun> ScoreRun(const results::RunResult& run) {
  ScoredRun scored;
  scored.seed = run.seed();
  scored.run = &run;
  for (const results::Evaluation& evaluation : run.evaluations()) {
    for (const results::SetEvaluation& set : evaluation.sets()) {
      if (set.contexts().empty()) {
        return absl::InvalidArgumentError(absl::StrCat("run ", RunName(run), ": set ",
                                                       ContextSetName(set.set()), " at step ",
                                                       evaluation.step(), " has no contexts"));
      }
      std::vector<double> context_means;
      for (const results::ContextReturns& context : set.contexts()) {
        if (context.episode_returns().empty() && context.num_episodes() <= 0) {
          return absl::InvalidArgumentError(absl::StrCat(
              "run ", RunName(run), ": set ", ContextSetName(set.set()), " at step ",
              evaluation.step(), ", context ", context.context_index(), " has no episode returns"));
        }
        context_means.push_back(results::ContextMeanReturn(context));
      }
      scored.aer_by_step[set.set()].emplace_back(evaluation.step(),
                                                 AverageEpisodicReturn(context_means));
    }
  }
  for (results::ContextSet set : PaperContextSets()) {
    auto it = scored.aer_by_step.find(set);
    if (it == scored.aer_by_step.end()) {
      return absl::InvalidArgumentError(
          absl::StrCat("run ", RunName(run), " has no evaluation of set ", ContextSetName(set)));
    }
    std::stable_sort(it->second.begin(), it->second.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<double> aers;
    for (const auto& [step, aer] : it->second) aers.push_back(aer);
    scored.score[set] = RunScore(aers);
  }
  return scored;
}

}  // namespace

const std::vector<ScoredRun>* RunGrid::Find(const std::string& env,
                                            const std::string& method) const {
  auto by_method = runs.find(env);
  if (by_method == runs.end()) return nullptr;
  auto cell = by_method->second.find(method);
  return cell == by_method->second.end() ? nullptr : &cell->second;
}

std::vector<Cell> Cells(const RunGrid& grid) {
  std::vector<Cell> cells;
  for (const std::string& env : grid.envs) {
    for (const std::string& method : grid.methods) {
      if (const std::vector<ScoredRun>* runs = grid.Find(env, method)) {
        cells.push_back({env, method, *runs});
      }
    }
  }
  return cells;
}

std::vector<const results::RunResult*> RunsOf(const Cell& cell) {
  std::vector<const results::RunResult*> runs;
  for (const ScoredRun& scored : cell.runs) runs.push_back(scored.run);
  return runs;
}

absl::StatusOr<RunGrid> ScoreRuns(absl::Span<const results::RunResult> runs) {
  RunGrid grid;
  std::vector<std::string> methods;
  std::set<std::string> envs;
  for (const results::RunResult& run : runs) {
    CTXRL_RETURN_IF_ERROR(BoundsForEnv(run.env()).status());
    CTXRL_ASSIGN_OR_RETURN(ScoredRun scored, ScoreRun(run));
    grid.runs[run.env()][run.method()].push_back(std::move(scored));
    methods.push_back(run.method());
    envs.insert(run.env());
  }
  grid.methods = OrderMethods(methods);
  for (const std::string& env : KnownEnvs()) {
    if (envs.count(env) > 0) grid.envs.push_back(env);
  }
  for (auto& [env, by_method] : grid.runs) {
    for (auto& [method, scored] : by_method) {
      std::sort(scored.begin(), scored.end(),
                [](const ScoredRun& a, const ScoredRun& b) { return a.seed < b.seed; });
    }
  }
  return grid;
}

std::string RunName(const results::RunResult& run) {
  return absl::StrCat("(", run.env(), ", ", run.method(), ", seed ", run.seed(), ")");
}

}  // namespace ctxrl::eval
