#include "tests/di_learning.h"

#include <algorithm>
#include <cstdio>

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "base/text_proto.h"
#include "contextual/run_config.pb.h"
#include "contextual/registry.h"
#include "results/scoring.h"
#include "rl/trainer.h"

namespace ctxrl::testing {

absl::StatusOr<results::RunResult> TrainOnDi(const std::string& method,
                                             const std::string& method_overrides,
                                             const DiBudget& budget) {
  CTXRL_ASSIGN_OR_RETURN(contextual::RunConfig config, contextual::MethodPreset(method));
  // the dynamics model's and the adapter's fields are read only by the methods that have them
  contextual::MethodConfig& m = *config.mutable_method();
  rl::SacConfig& sac = *m.mutable_sac();
  if (const int width = budget.network_width; width > 0) {
    sac.clear_hidden_sizes();
    m.mutable_dynamics()->clear_hidden_sizes();
    for (int layer = 0; layer < 2; ++layer) {
      sac.add_hidden_sizes(width);
      m.mutable_dynamics()->add_hidden_sizes(width);
    }
    m.mutable_adapter()->set_bottleneck(std::max(1, width / 8));
  }
  contextual::MethodConfig overrides;
  CTXRL_RETURN_IF_ERROR(ParseTextProto(method_overrides, "MethodConfig", &overrides));
  MergeOverrides(overrides, &m);
  rl::ScheduleConfig& schedule = *config.mutable_schedule();
  rl::EvaluationConfig& evaluation = *config.mutable_evaluation();
  schedule.set_learning_starts(budget.learning_starts);
  schedule.set_total_steps(budget.total_steps);
  evaluation.set_every(std::min(budget.eval_every, budget.total_steps));
  evaluation.set_episodes(budget.eval_episodes);
  config.mutable_execution()->set_gemm_threads(budget.gemm_threads);
  sac.set_critic_learning_rate(1e-3);
  sac.set_alpha_learning_rate(1e-3);
  if (budget.diagnostics_every > 0) {
    config.mutable_execution()->set_diagnostics_every(budget.diagnostics_every);
  }
  CTXRL_ASSIGN_OR_RETURN(rl::AgentFactory make, contextual::MakeAgentFactory(config));
  rl::TrainerOptions options;
  options.env = budget.env;
  options.schedule = config.schedule();
  options.evaluation = config.evaluation();
  options.execution = config.execution();
  options.make_agent = make;
  options.config_text = TextProtoString(config);
  options.seed = budget.seed;
  options.show_progress = false;
  options.diagnostics_path = budget.diagnostics_path;
  options.checkpoint_path = budget.checkpoint_path;
  CTXRL_ASSIGN_OR_RETURN(results::RunResult run, rl::Train(options));
  std::printf("%s", rl::ResultTable(run).c_str());
  return run;
}

double FinalAer(const results::RunResult& run, results::ContextSet set) {
  const results::Evaluation& last = run.evaluations(run.evaluations_size() - 1);
  for (const results::SetEvaluation& s : last.sets()) {
    if (s.set() == set) return results::SetAverageReturn(s);
  }
  return 0.0;
}

double Score(const results::RunResult& run, results::ContextSet set) {
  std::vector<double> aers;
  for (const results::Evaluation& evaluation : run.evaluations()) {
    for (const results::SetEvaluation& s : evaluation.sets()) {
      if (s.set() == set) aers.push_back(results::SetAverageReturn(s));
    }
  }
  return aers.empty() ? 0.0 : results::RunScore(aers);
}

absl::StatusOr<std::vector<double>> TrainSeedsUntilMajority(const std::string& method,
                                                            const std::string& method_overrides,
                                                            int num_seeds, double threshold,
                                                            DiBudget budget) {
  const int majority = num_seeds / 2 + 1;
  std::vector<double> aers;
  while (static_cast<int>(aers.size()) < num_seeds) {
    const int above = CountAbove(aers, threshold);
    if (above >= majority || static_cast<int>(aers.size()) - above >= majority) break;
    budget.seed = static_cast<int>(aers.size());
    std::printf("%s, seed %d:\n", method.c_str(), budget.seed);
    CTXRL_ASSIGN_OR_RETURN(results::RunResult run, TrainOnDi(method, method_overrides, budget));
    aers.push_back(Score(run, results::CONTEXT_SET_TRAIN));
  }
  return aers;
}

int CountAbove(const std::vector<double>& aers, double threshold) {
  int above = 0;
  for (double aer : aers) above += aer > threshold ? 1 : 0;
  return above;
}

std::string AersBySeed(const std::vector<double>& aers) {
  return absl::StrJoin(
      aers, " / ", [](std::string* out, double aer) { absl::StrAppendFormat(out, "%.1f", aer); });
}

}  // namespace ctxrl::testing
