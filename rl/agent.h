// File: rl/agent.h
//
// What the training loop (rl/trainer.h) drives: an agent that acts on what the trainer hands
// each env instance — its observation, its true context, and the window of its K previous
// transitions — and learns from stratified replay batches, one update per vector step. SAC
// conditioned by a context method is one (rl/sac_agent.h: DR, Concat, DA and the DMA family);
// the recurrent Amago-style agent (rl/amago/) is another. The trainer knows nothing else of
// either.
#ifndef CTXRL_RL_AGENT_H_
#define CTXRL_RL_AGENT_H_

#include <functional>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "rl/context_method.h"
#include "rl/replay_buffer.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {

// The run an agent is built for, and its action bounds.
struct AgentEnvironment : RunEnvironment {
  std::vector<double> action_minimum;  // [action_dim], finite
  std::vector<double> action_maximum;  // [action_dim], finite, > minimum
};

// One named scalar an update measured ("critic_loss", "alpha"), for training diagnostics.
struct Diagnostic {
  std::string name;
  double value = 0.0;
};

class Agent {
 public:
  virtual ~Agent() = default;

  // The name results carry, as the paper writes it ("DR", "DMA*-SH", "Amago").
  virtual std::string name() const = 0;
  // K: the previous transitions each acting input and replay sample carries, >= 0.
  virtual int window() const = 0;

  // One update on a replay batch (MultiContextReplayBuffer::Sample). InternalError naming the
  // loss and the update when a loss is not finite (that step is not applied).
  virtual absl::Status Update(const TransitionBatch& batch) = 0;
  // Actions [N, action_dim] within the bounds for the N rows of `inputs` (observations,
  // contexts, windows with their first flags): sampled with exploration when collecting,
  // the deterministic policy when `deterministic` (evaluation).
  virtual tensor::Tensor Act(const TransitionBatch& inputs, bool deterministic) = 0;
  // The inferred context of each row as evaluation computes it, [N, z_dim], for the
  // representation analysis; undefined when the agent infers none.
  virtual tensor::Tensor Representation(const TransitionBatch& inputs) { return tensor::Tensor(); }
  // What the last Update measured, the same names in the same order after every update (the
  // trainer's diagnostics, docs/experiments.md); empty before the first.
  virtual std::vector<Diagnostic> LastDiagnostics() const { return {}; }

  // Everything the agent's future depends on (networks, optimizers, random streams, counters,
  // statistics) as bytes, and back, all or nothing: an agent restored from them acts and
  // learns bit for bit as this one would. `where` names the bytes' source in errors
  // (nn::RestoreCheckpoint's: DataLoss for damaged bytes, FailedPrecondition for another
  // agent's).
  virtual absl::StatusOr<std::string> SaveState() const = 0;
  virtual absl::Status LoadState(absl::string_view state, absl::string_view where) = 0;

  // SaveState written atomically to `path`, and LoadState from it; errors name the file.
  absl::Status SaveCheckpoint(const std::string& path) const;
  absl::Status LoadCheckpoint(const std::string& path);
};

// Builds an agent for a run; errors (InvalidArgument naming the config field) when its config
// contradicts the environment.
using AgentFactory =
    std::function<absl::StatusOr<std::unique_ptr<Agent>>(const AgentEnvironment& environment)>;

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_AGENT_H_
