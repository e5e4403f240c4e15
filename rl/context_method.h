// File: rl/context_method.h
//
// The seam between SAC and a contextual-RL method (docs/architecture.md, "the method seam").
// SAC is written once and knows no method; a method turns a batch — observations, the true
// context of each row, and the window of the K transitions before each row — into what each
// of SAC's networks consumes besides its usual input:
//   * features appended to the network's first-layer input (Concat: the explicit context;
//     DMA, DMA-Pearl, DMA*: the inferred z), and/or
//   * per-sample adapter weights for the slot after the network's trunk,
//     h ← ReLU(h + A(h)) (DA: one hypernetwork per network on the explicit context;
//     DMA*-SH: the dynamics model's hypernetwork on z, shared and detached).
// It also owns what it trains with its own losses (dynamics model, encoder, KL) and says
// which of its parameters SAC's losses train.
//
// How a batch flows (SacLearner::Update):
//   1. Update(batch): the forward half of one step of the method's own losses, returning the
//      tensors the RL steps of this update condition on ("conditioning inputs": the explicit
//      context, or z, or the formed adapter weights). Randomness (masks, subsets) is drawn
//      here, outside SAC's loss graphs, so compiled losses see fresh values every update.
//      Then ApplyUpdate(): the backward half and the method's optimizer steps. With two GEMM
//      threads SAC runs it on the second core while its RL steps run on the first: the two
//      share no state, so the numbers are those of running them one after the other.
//   2. Inside every SAC loss (traced once when compiled), Condition(network, inputs) maps the
//      inputs, as Vars, to each network's Conditioning. Gradients reach exactly what the Vars
//      lead to: the method's RlParameters(network) (DA's hypernetworks) and nothing else, since
//      the inputs are constants (what RL losses must not train is detached by construction).
// Acting calls ConditioningInputs(batch, training) and Condition(kActor, ...) the same way.
//
// Targets: RlParameters(kTargetCritic_i) are Polyak copies of RlParameters(kCritic_i), entry
// by entry; SAC copies them at construction and averages them with its own target critics.
#ifndef CTXRL_RL_CONTEXT_METHOD_H_
#define CTXRL_RL_CONTEXT_METHOD_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "autodiff/var.h"
#include "base/rng.h"
#include "envs/context_sets.h"
#include "nn/adam.h"
#include "nn/adapter.h"
#include "nn/parameter_set.h"
#include "rl/replay_buffer.h"
#include "rl/sac_config.pb.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {

// SAC's networks, as a method addresses them.
enum class SacNetwork { kActor, kCritic1, kCritic2, kTargetCritic1, kTargetCritic2 };

// What one network consumes besides its usual input, for every row of a batch.
struct Conditioning {
  // [B, feature_dim], appended to the first layer's input; undefined when feature_dim is 0.
  autodiff::Var features;
  // The weights of the adapter after the trunk; empty when the method has no adapter.
  nn::AdapterWeights adapter;
};

// How a method conditions SAC, fixed at construction.
struct ConditioningSpec {
  // K, the previous transitions each row needs (replay and acting windows), >= 0.
  int window = 0;
  // Width of the features appended to every network's input, >= 0.
  int feature_dim = 0;
  // Whether actor and critics carry an adapter slot after their trunk.
  bool adapter = false;
};

// What one step of the method's own losses reports.
struct MethodUpdate {
  // The method's own loss (0 for none); finite, or SAC stops the run.
  double loss = 0.0;
  // The conditioning inputs for this update's RL steps (see the file comment).
  std::vector<tensor::Tensor> conditioning_inputs;
  // Whether ApplyUpdate has a step to apply (SAC then overlaps it with its RL steps).
  bool step_pending = false;
  // Whether conditioning_inputs are buffers the method keeps, at the same addresses, from one
  // update to the next (a compiled step's outputs), unchanged until its next Update: SAC's RL
  // steps then read them in place rather than copying them.
  bool conditioning_kept = false;
};

// What any agent of a run is built for: the run's env, its dimensions and explicit context,
// the seed its randomness derives from, and whether its losses run compiled.
struct RunEnvironment {
  std::string env;  // registered env name ("di", "cartpole", ...)
  int observation_dim = 0;
  int action_dim = 0;
  // The parameters of the explicit context, in the order of TransitionBatch::contexts'
  // columns (Table 1's order), with their training ranges.
  std::vector<envs::ContextRange> context;
  uint64_t seed = 0;
  bool compiled_updates = true;  // ExecutionConfig.compiled_updates
};

// What a context method is built for: the run, and the SAC learner it conditions.
struct MethodEnvironment : RunEnvironment {
  SacConfig sac;  // validated; hidden_sizes resolved (never empty)
};

class ContextMethod {
 public:
  virtual ~ContextMethod() = default;

  // The method's name as the paper writes it ("DR", "Concat", "DA", "DMA*-SH").
  virtual std::string name() const = 0;
  virtual ConditioningSpec spec() const = 0;

  // The conditioning inputs for `batch` (observations, contexts and, with a window, the
  // window tensors; other fields unused), computed without training anything. `training`
  // selects training-time behaviour (masking, random subsets, sampled z) over evaluation's.
  virtual std::vector<tensor::Tensor> ConditioningInputs(const TransitionBatch& batch,
                                                         bool training) = 0;

  // The forward half of one step of the method's own losses on `batch` (a replay sample),
  // and the conditioning inputs for the RL steps of the same update. InternalError naming the
  // loss if it is not finite (the step is then not applied).
  virtual absl::StatusOr<MethodUpdate> Update(const TransitionBatch& batch) = 0;

  // The rest of that step: back-propagation and the method's optimizer steps. Called once
  // after every Update that returned step_pending, before anything else of the method's;
  // possibly on another thread while SAC's RL steps run, so it touches only what the
  // method's own losses train (never RlParameters, nor the returned conditioning inputs).
  virtual void ApplyUpdate() {}

  // The conditioning of `network` from Vars holding ConditioningInputs (in their order).
  // Called inside SAC's losses, traced when they are compiled: pure in `inputs` and the
  // method's parameters. REQUIRES: the inputs' shapes as ConditioningInputs returns them.
  virtual Conditioning Condition(SacNetwork network,
                                 absl::Span<const autodiff::Var> inputs) const = 0;

  // The method's parameters that `network`'s RL loss trains (kActor: the actor loss,
  // kCritic1/2: the critic loss), or, for kTargetCritic1/2, their Polyak copies. Default none.
  virtual const nn::ParameterSet& RlParameters(SacNetwork network) const { return empty_; }

  // Everything else the method owns, trained by its own losses, and those losses' optimizers
  // (by name): saved and restored with SAC's checkpoint. Default none.
  virtual const nn::ParameterSet& OwnParameters() const { return empty_; }
  virtual std::vector<std::pair<std::string, nn::Adam*>> OwnOptimizers() { return {}; }
  // The method's random streams (masks, subsets, sampled z), by name: saved and restored with
  // SAC's state so that a resumed run draws what an uninterrupted one would. Default none.
  virtual std::vector<std::pair<std::string, Rng*>> OwnStreams() { return {}; }

  // The names (in OwnParameters) of the parameters the method's own loss reaches on `batch`
  // with a non-zero gradient, computed eagerly, changing no parameter. Default none.
  virtual std::vector<std::string> OwnLossReach(const TransitionBatch& batch) { return {}; }

  // The inferred context of each row of `batch` as evaluation computes it (deterministic),
  // [B, z_dim], for the representation analysis; undefined for methods without one.
  virtual tensor::Tensor Representation(const TransitionBatch& batch) { return tensor::Tensor(); }

 private:
  nn::ParameterSet empty_;
};

// Domain randomisation (DR): no window, no features, no adapter, no loss.
class NoContextMethod final : public ContextMethod {
 public:
  std::string name() const override { return "DR"; }
  ConditioningSpec spec() const override { return {}; }
  std::vector<tensor::Tensor> ConditioningInputs(const TransitionBatch&, bool) override {
    return {};
  }
  absl::StatusOr<MethodUpdate> Update(const TransitionBatch&) override { return MethodUpdate(); }
  Conditioning Condition(SacNetwork, absl::Span<const autodiff::Var>) const override { return {}; }
};

// Builds a method for a run; errors (InvalidArgument naming the config field) when the
// method's config contradicts the environment or SAC's networks.
using MethodFactory = std::function<absl::StatusOr<std::unique_ptr<ContextMethod>>(
    const MethodEnvironment& environment)>;

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_CONTEXT_METHOD_H_
