// File: rl/context_module.h
//
// The seam through which a contextual-RL method feeds the SAC agent (DESIGN.md §4). SAC is
// written once; a method is a ContextModule that, for a batch of samples (observations and,
// if it asks for them, the windows of the K transitions before each sample), yields extra
// features that are appended to the actor's input (s, f) and to each critic's input
// (s, a, f), and trains itself with its own auxiliary loss. The same features are used for s
// and s' of a transition (the reference computes one z per sampled window, notes §3).
//
// Domain randomisation (DR) is the module that provides nothing: NoContextModule.
// Later methods: explicit context (Concat), inferred context z (DMA, DMA*), generated
// adapter weights (DMA*-SH); those may need more than features and will widen this
// interface then.
#ifndef CTXRL_RL_CONTEXT_MODULE_H_
#define CTXRL_RL_CONTEXT_MODULE_H_

#include <string>

#include "absl/status/statusor.h"
#include "autodiff/var.h"
#include "rl/replay_buffer.h"

namespace ctxrl::rl {

class ContextModule {
 public:
  virtual ~ContextModule() = default;

  // The method's name as the paper writes it ("DR", "Concat", "DMA*-SH").
  virtual std::string name() const = 0;
  // K: how many previous transitions each sample needs (the replay window), >= 0.
  virtual int window() const = 0;
  // Width of the features appended to actor and critic inputs, >= 0.
  virtual int feature_dim() const = 0;

  // Features for the B rows of `batch` (its observations, context_indices and, if window() > 0,
  // its window tensors), [B, feature_dim()]; an undefined Var when feature_dim() == 0. The
  // learner detaches them (RL losses do not train the module, notes §11.7). `training` selects
  // the training-time behaviour (masking, random subsets) over the evaluation one.
  virtual autodiff::Var Features(const TransitionBatch& batch, bool training) = 0;

  // One step of the module's own loss on `batch`, called by the learner at the start of
  // every update. Returns the loss value (0 for none); InternalError naming the loss if it is
  // not finite.
  virtual absl::StatusOr<double> Update(const TransitionBatch& batch) = 0;
};

// Domain randomisation: no window, no features, no loss.
class NoContextModule final : public ContextModule {
 public:
  std::string name() const override { return "DR"; }
  int window() const override { return 0; }
  int feature_dim() const override { return 0; }
  autodiff::Var Features(const TransitionBatch&, bool) override { return autodiff::Var(); }
  absl::StatusOr<double> Update(const TransitionBatch&) override { return 0.0; }
};

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_CONTEXT_MODULE_H_
