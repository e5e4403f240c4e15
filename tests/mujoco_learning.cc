#include "tests/mujoco_learning.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "base/text_proto.h"
#include "contextual/registry.h"
#include "contextual/run_config.pb.h"
#include "envs/context_sets.h"
#include "envs/env.h"
#include "envs/registry.h"
#include "results/results.pb.h"
#include "results/scoring.h"
#include "rl/trainer.h"

namespace ctxrl::testing {
namespace {

const results::SetEvaluation* TrainSet(const results::Evaluation& evaluation) {
  for (const results::SetEvaluation& s : evaluation.sets()) {
    if (s.set() == results::CONTEXT_SET_TRAIN) return &s;
  }
  return nullptr;
}

}  // namespace

absl::StatusOr<std::vector<envs::Context>> EvaluationContexts(const std::string& env,
                                                              const MujocoBudget& budget) {
  if (!budget.train_contexts.empty()) return budget.train_contexts;
  return envs::MakeContextSet(env, envs::ContextSetKind::kTrain);
}

absl::StatusOr<results::RunResult> TrainOnMujoco(const std::string& env, const std::string& method,
                                                 const MujocoBudget& budget) {
  CTXRL_ASSIGN_OR_RETURN(contextual::RunConfig config, contextual::MethodPreset(method));
  rl::SacConfig& sac = *config.mutable_method()->mutable_sac();
  if (budget.network_width > 0) {
    sac.clear_hidden_sizes();
    for (int layer = 0; layer < 2; ++layer) sac.add_hidden_sizes(budget.network_width);
  }
  if (budget.reference_learning_rates) {
    sac.set_critic_learning_rate(1e-3);
    sac.set_alpha_learning_rate(1e-3);
  }
  rl::ScheduleConfig& schedule = *config.mutable_schedule();
  schedule.set_num_train_envs(budget.num_train_envs);
  schedule.set_learning_starts(budget.learning_starts);
  schedule.set_total_steps(budget.total_steps);
  schedule.set_batch_per_context(budget.batch_per_context);
  rl::EvaluationConfig& evaluation = *config.mutable_evaluation();
  evaluation.set_every(std::min(budget.eval_every, budget.total_steps));
  evaluation.set_episodes(budget.eval_episodes);
  config.mutable_execution()->set_gemm_threads(1);
  CTXRL_ASSIGN_OR_RETURN(rl::AgentFactory make, contextual::MakeAgentFactory(config));
  rl::TrainerOptions options;
  options.env = env;
  options.schedule = config.schedule();
  options.evaluation = config.evaluation();
  options.execution = config.execution();
  options.make_agent = make;
  options.config_text = TextProtoString(config);
  options.train_contexts = budget.train_contexts;
  options.evaluate_eval_sets = false;
  options.seed = static_cast<uint64_t>(budget.seed);
  options.show_progress = false;
  CTXRL_ASSIGN_OR_RETURN(results::RunResult run, rl::Train(options));
  std::printf("%s", rl::ResultTable(run).c_str());
  return run;
}

double TrainScore(const results::RunResult& run) {
  std::vector<double> aers;
  for (const results::Evaluation& evaluation : run.evaluations()) {
    if (const results::SetEvaluation* s = TrainSet(evaluation)) {
      aers.push_back(results::SetAverageReturn(*s));
    }
  }
  return aers.empty() ? 0.0 : results::RunScore(aers);
}

double InitialTrainAer(const results::RunResult& run) {
  if (run.evaluations_size() == 0) return 0.0;
  const results::SetEvaluation* s = TrainSet(run.evaluations(0));
  return s == nullptr ? 0.0 : results::SetAverageReturn(*s);
}

double TrainScoreWhere(const results::RunResult& run, const std::string& name, double value) {
  std::vector<double> aers;
  for (const results::Evaluation& evaluation : run.evaluations()) {
    const results::SetEvaluation* s = TrainSet(evaluation);
    if (s == nullptr) continue;
    // the AER of the matching contexts: the mean of their mean returns
    double sum = 0.0;
    int n = 0;
    for (const results::ContextReturns& context : s->contexts()) {
      for (const results::ContextValue& v : context.values()) {
        if (v.name() == name && v.value() == value) {
          sum += results::ContextMeanReturn(context);
          ++n;
        }
      }
    }
    if (n > 0) aers.push_back(sum / n);
  }
  return aers.empty() ? 0.0 : results::RunScore(aers);
}

absl::StatusOr<double> RandomPolicyAer(const std::string& env,
                                       const std::vector<envs::Context>& contexts, int episodes) {
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<envs::Env> instance, envs::MakeEnv(env));
  const envs::EnvSpec& spec = instance->spec();
  double sum_over_contexts = 0.0;
  for (const envs::Context& context : contexts) {
    CTXRL_RETURN_IF_ERROR(instance->SetContext(context));
    double sum = 0.0;
    for (int e = 0; e < episodes; ++e) {
      CTXRL_ASSIGN_OR_RETURN(envs::TimeStep t, instance->Reset(static_cast<uint64_t>(e)));
      Rng rng(static_cast<uint64_t>(e), 1);
      std::vector<double> action(static_cast<size_t>(spec.action.dim));
      while (!t.last()) {
        for (size_t i = 0; i < action.size(); ++i) {
          action[i] = rng.Uniform(spec.action.minimum[i], spec.action.maximum[i]);
        }
        CTXRL_ASSIGN_OR_RETURN(t, instance->Step(action));
        sum += t.reward;
      }
    }
    sum_over_contexts += sum / episodes;
  }
  return contexts.empty() ? 0.0 : sum_over_contexts / static_cast<double>(contexts.size());
}

}  // namespace ctxrl::testing
