// File: rl/sac_agent.h
//
// SAC conditioned by a context method (rl/context_method.h) as an Agent for the training loop:
// the method and the learner it drives, built together for a run.
#ifndef CTXRL_RL_SAC_AGENT_H_
#define CTXRL_RL_SAC_AGENT_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rl/agent.h"
#include "rl/context_method.h"
#include "rl/sac.h"

namespace ctxrl::rl {

class SacAgent final : public Agent {
 public:
  // The learner is built with `config` for `environment`, with the method's conditioning and
  // the run seed. REQUIRES: `config` passed ValidateSacConfig.
  SacAgent(std::unique_ptr<ContextMethod> method, const SacConfig& config,
           const AgentEnvironment& environment);

  std::string name() const override { return method_->name(); }
  int window() const override { return method_->spec().window; }
  absl::Status Update(const TransitionBatch& batch) override;
  tensor::Tensor Act(const TransitionBatch& inputs, bool deterministic) override;
  tensor::Tensor Representation(const TransitionBatch& inputs) override;
  // SacMetrics of the last update: each critic's loss where the critics step apart (their sum
  // always), mean Q1 and TD target, actor loss, entropy, alpha and its loss, the method's loss.
  std::vector<Diagnostic> LastDiagnostics() const override;
  absl::StatusOr<std::string> SaveState() const override { return learner_->SaveState(); }
  absl::Status LoadState(absl::string_view state, absl::string_view where) override {
    return learner_->LoadState(state, where);
  }

  ContextMethod& method() { return *method_; }
  SacLearner& learner() { return *learner_; }

 private:
  std::unique_ptr<ContextMethod> method_;
  std::unique_ptr<SacLearner> learner_;
  std::optional<SacMetrics> last_metrics_;
};

// An AgentFactory building `make_method`'s method (null: DR) and SAC with `config` around it.
// The agent's errors: InvalidArgument from ValidateSacConfig, the method factory's.
AgentFactory SacAgentFactory(SacConfig config, MethodFactory make_method);

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_SAC_AGENT_H_
