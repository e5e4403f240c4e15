#include "eval/oracle/evaluation.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "envs/registry.h"
#include "envs/vector_env.h"
#include "results/scoring.h"
#include "rl/trainer.h"

namespace ctxrl::eval::oracle {
namespace {

// rl/trainer.cc, Trainer::Setup: "evaluation envs: a derived seed, so that no evaluation
// episode replays a training one"

absl::Status WithContext(const absl::Status& status, const std::string& env_name, int index,
                         const envs::Context& context) {
  return absl::Status(status.code(), absl::StrCat(env_name, " context ", index, " (",
                                                  context.ToString(), "): ", status.message()));
}

}  // namespace

absl::Status ValidateEvaluationProtocol(const EvaluationProtocol& protocol) {
  if (protocol.evaluation_index < 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "EvaluationProtocol.evaluation_index = ", protocol.evaluation_index, ": want >= 0"));
  }
  if (protocol.episodes_per_context < 1) {
    return absl::InvalidArgumentError(absl::StrCat("EvaluationProtocol.episodes_per_context = ",
                                                   protocol.episodes_per_context, ": want >= 1"));
  }
  return absl::OkStatus();
}

uint64_t EvaluationSeed(uint64_t run_seed) { return rl::EvaluationSeed(run_seed); }

uint64_t EvaluationEpisodeSeed(const EvaluationProtocol& protocol, uint64_t set_stream,
                               int context_index, int episode) {
  // Trainer::Evaluate: episodes_started + resets * e + k, with episodes_started advanced by
  // resets * eval_episodes per evaluation; the episode starts at its last reset
  const int64_t resets = protocol.warm_up ? 2 : 1;
  const int64_t started =
      int64_t{protocol.evaluation_index} * resets * protocol.episodes_per_context;
  return envs::EpisodeSeed(EvaluationSeed(protocol.run_seed), set_stream, context_index,
                           started + resets * episode + (resets - 1));
}

absl::StatusOr<SetReturns> EvaluateContexts(const EnvFactory& make_env, const std::string& env_name,
                                            const std::vector<envs::Context>& contexts,
                                            uint64_t set_stream, const EvaluationProtocol& protocol,
                                            const ControllerFactory& make_controller) {
  CTXRL_RETURN_IF_ERROR(ValidateEvaluationProtocol(protocol));
  if (contexts.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("no contexts to evaluate for ", env_name));
  }
  SetReturns set;
  for (size_t c = 0; c < contexts.size(); ++c) {
    const int index = static_cast<int>(c);
    // one context's episodes; any error names the context
    auto run_context = [&]() -> absl::Status {
      CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<envs::Env> env, make_env());
      CTXRL_RETURN_IF_ERROR(env->SetContext(contexts[c]));
      const envs::Context& context = env->context();
      CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<Controller> controller,
                             make_controller(env_name, context));
      set.controller = controller->name();
      std::vector<double> returns;
      for (int e = 0; e < protocol.episodes_per_context; ++e) {
        CTXRL_ASSIGN_OR_RETURN(envs::TimeStep ts,
                               env->Reset(EvaluationEpisodeSeed(protocol, set_stream, index, e)));
        CTXRL_RETURN_IF_ERROR(controller->Reset(ts.observation, env->spec().max_episode_steps));
        double episode_return = 0.0;
        while (!ts.last()) {
          CTXRL_ASSIGN_OR_RETURN(ts, env->Step(controller->Act(ts.observation)));
          episode_return += ts.reward;
        }
        returns.push_back(episode_return);
      }
      set.contexts.push_back(context);
      double sum = 0.0;
      for (double episode_return : returns) sum += episode_return;
      set.mean_returns.push_back(sum / static_cast<double>(returns.size()));
      set.returns.push_back(std::move(returns));
      return absl::OkStatus();
    };
    const absl::Status status = run_context();
    if (!status.ok()) return WithContext(status, env_name, index, contexts[c]);
  }
  set.aer = results::AverageEpisodicReturn(set.mean_returns);
  return set;
}

absl::StatusOr<SetReturns> EvaluateContextSet(const std::string& env_name,
                                              envs::ContextSetKind kind,
                                              const EvaluationProtocol& protocol,
                                              const ControllerFactory& make_controller) {
  CTXRL_ASSIGN_OR_RETURN(std::vector<envs::Context> contexts,
                         envs::MakeContextSet(env_name, kind, 20));
  return EvaluateContexts([&] { return envs::MakeEnv(env_name); }, env_name, contexts,
                          static_cast<uint64_t>(kind), protocol, make_controller);
}

}  // namespace ctxrl::eval::oracle
