#include "rl/sac_agent.h"

#include <utility>

#include "base/status_macros.h"

namespace ctxrl::rl {

SacAgent::SacAgent(std::unique_ptr<ContextMethod> method, const AgentEnvironment& environment)
    : method_(std::move(method)) {
  SacDimensions dims;
  dims.observation_dim = environment.observation_dim;
  dims.action_dim = environment.action_dim;
  dims.action_minimum = environment.action_minimum;
  dims.action_maximum = environment.action_maximum;
  learner_ = std::make_unique<SacLearner>(environment.sac, dims, method_.get(), environment.seed);
}

absl::Status SacAgent::Update(const TransitionBatch& batch) {
  return learner_->Update(batch).status();
}

tensor::Tensor SacAgent::Act(const TransitionBatch& inputs, bool deterministic) {
  return learner_->Act(inputs, deterministic);
}

tensor::Tensor SacAgent::Representation(const TransitionBatch& inputs) {
  return method_->Representation(inputs);
}


AgentFactory SacAgentFactory(MethodFactory make_method) {
  return [make_method](const AgentEnvironment& environment)
             -> absl::StatusOr<std::unique_ptr<Agent>> {
    std::unique_ptr<ContextMethod> method;
    if (make_method) {
      CTXRL_ASSIGN_OR_RETURN(method, make_method(environment));
    } else {
      method = std::make_unique<NoContextMethod>();
    }
    return std::unique_ptr<Agent>(std::make_unique<SacAgent>(std::move(method), environment));
  };
}

}  // namespace ctxrl::rl
