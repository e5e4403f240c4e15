#include "rl/sac_agent.h"

#include <utility>

#include "base/status_macros.h"
#include "rl/sac_config.h"

namespace ctxrl::rl {

SacAgent::SacAgent(std::unique_ptr<ContextMethod> method, const SacConfig& config,
                   const AgentEnvironment& environment)
    : method_(std::move(method)) {
  SacDimensions dims;
  dims.observation_dim = environment.observation_dim;
  dims.action_dim = environment.action_dim;
  dims.action_minimum = environment.action_minimum;
  dims.action_maximum = environment.action_maximum;
  learner_ = std::make_unique<SacLearner>(config, dims, method_.get(), environment.seed,
                                          environment.compiled_updates);
}

absl::Status SacAgent::Update(const TransitionBatch& batch) {
  absl::StatusOr<SacMetrics> metrics = learner_->Update(batch);
  if (!metrics.ok()) return metrics.status();
  // the actor's values are those of its last step (it steps every policy_frequency updates)
  if (!metrics->actor_updated && last_metrics_.has_value()) {
    metrics->actor_loss = last_metrics_->actor_loss;
    metrics->entropy = last_metrics_->entropy;
    metrics->alpha_loss = last_metrics_->alpha_loss;
  }
  last_metrics_ = *metrics;
  return absl::OkStatus();
}

std::vector<Diagnostic> SacAgent::LastDiagnostics() const {
  if (!last_metrics_.has_value()) return {};
  const SacMetrics& m = *last_metrics_;
  return {{"critic_loss", m.critic_loss}, {"critic1_loss", m.critic1_loss},
          {"critic2_loss", m.critic2_loss}, {"q1", m.q1},
          {"target", m.target},           {"actor_loss", m.actor_loss},
          {"entropy", m.entropy},         {"alpha", m.alpha},
          {"alpha_loss", m.alpha_loss},   {"method_loss", m.context_loss}};
}

tensor::Tensor SacAgent::Act(const TransitionBatch& inputs, bool deterministic) {
  return learner_->Act(inputs, deterministic);
}

tensor::Tensor SacAgent::Representation(const TransitionBatch& inputs) {
  return method_->Representation(inputs);
}

AgentFactory SacAgentFactory(SacConfig config, MethodFactory make_method) {
  // the method sees the learner's networks as they are built: hidden_sizes never empty
  const std::vector<int64_t> widths = HiddenSizes(config);
  config.clear_hidden_sizes();
  for (int64_t width : widths) config.add_hidden_sizes(static_cast<int32_t>(width));
  return [config, make_method](const AgentEnvironment& environment)
             -> absl::StatusOr<std::unique_ptr<Agent>> {
    CTXRL_RETURN_IF_ERROR(ValidateSacConfig(config));
    std::unique_ptr<ContextMethod> method;
    if (make_method) {
      MethodEnvironment method_environment;
      static_cast<RunEnvironment&>(method_environment) = environment;
      method_environment.sac = config;
      CTXRL_ASSIGN_OR_RETURN(method, make_method(method_environment));
    } else {
      method = std::make_unique<NoContextMethod>();
    }
    return std::unique_ptr<Agent>(
        std::make_unique<SacAgent>(std::move(method), config, environment));
  };
}

}  // namespace ctxrl::rl
