// File: contextual/methods/inferred_context.h
//
// The inferred-context family (paper §4; docs/methods.md): the context is never given; an LSTM
// encoder (contextual/context_encoder.h) infers z from the K transitions before each sample
// and is trained only through a forward dynamics model (contextual/dynamics_model.h). The four
// methods of Table 2 are presets of this one class:
//
//   DMA        z appended to the inputs of the model, the actor and the critics; no mask, no
//              norms;
//   DMA-Pearl  the same with a Gaussian z and the KL term (EncoderConfig.probabilistic);
//   DMA*       random input masking, AvgL1Norm on the embedding, SimNorm on z;
//   DMA*-SH    z only feeds the model's hypernetwork; actor, critics and target critics apply
//              the adapter weights it generates for the same z, detached, and z is not
//              concatenated (CONTEXT_USE_SHARED_HYPERNETWORK).
//
// One update (Update): the dynamics loss on the replay batch — encoder, model and (DMA*-SH)
// hypernetwork trained by it alone — and, from the same pass, the conditioning of this
// update's RL steps: z (concatenating methods) or the hypernetwork's weights for that z, formed
// once without a gradient (DMA*-SH). The reference draws a fresh z (new masks and subset) for
// its critic step after the model's step; here the RL steps read the z of the model's pass,
// before its step: one encoder pass and one weight generation per update instead of two, and
// RL and dynamics losses of one update see the same representation. RL losses never reach the
// encoder, the model or the hypernetwork: what they read are constants. With
// DynamicsConfig.consumer_hypernetwork_tau < 1 (not the paper's) the RL networks read the
// weights of a Polyak copy of the hypernetwork instead, formed apart from the model's.
#ifndef CTXRL_CONTEXTUAL_METHODS_INFERRED_CONTEXT_H_
#define CTXRL_CONTEXTUAL_METHODS_INFERRED_CONTEXT_H_

#include <cstdint>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "base/rng.h"
#include "contextual/context_encoder.h"
#include "contextual/dynamics_model.h"
#include "contextual/method_config.pb.h"
#include "nn/adam.h"
#include "nn/named_step.h"
#include "rl/context_method.h"

namespace ctxrl::contextual {

// K of an env when EncoderConfig.window is 0: 128 for the DM Control envs (cartpole,
// ball_in_cup, walker), 24 otherwise (Table 3).
int DefaultWindow(absl::string_view env);

class InferredContextMethod final : public rl::ContextMethod {
 public:
  // `paper_name` is what name() returns ("DMA*-SH"). InvalidArgument, naming the field, if the
  // window's subset has no token, or with the shared hypernetwork if the model's trunk is not
  // as wide as SAC's (actor and critics apply its adapter) or the bottleneck is wider.
  static absl::StatusOr<std::unique_ptr<InferredContextMethod>> Create(
      const MethodConfig& config, const rl::MethodEnvironment& environment,
      std::string paper_name);

  std::string name() const override { return paper_name_; }
  rl::ConditioningSpec spec() const override;
  // Concatenating: {z [B, z_dim]}; shared: {W1 [B, k, f], b1 [B, k], W2 [B, f, k], b2 [B, f]}.
  std::vector<tensor::Tensor> ConditioningInputs(const rl::TransitionBatch& batch,
                                                 bool training) override;
  // InternalError "dynamics loss is <value> at update <n>" if it is not finite.
  absl::StatusOr<rl::MethodUpdate> Update(const rl::TransitionBatch& batch) override;
  void ApplyUpdate() override;
  rl::Conditioning Condition(rl::SacNetwork network,
                             absl::Span<const autodiff::Var> inputs) const override;
  const nn::ParameterSet& OwnParameters() const override { return parameters_; }
  std::vector<std::pair<std::string, nn::Adam*>> OwnOptimizers() override;
  std::vector<std::pair<std::string, Rng*>> OwnStreams() override { return {{"rng", &rng_}}; }
  std::vector<std::string> OwnLossReach(const rl::TransitionBatch& batch) override;
  tensor::Tensor Representation(const rl::TransitionBatch& batch) override;

  const ContextEncoder& encoder() const { return *encoder_; }
  const DynamicsModel& dynamics() const { return *dynamics_; }
  // The hypernetwork whose weights the RL networks read: the model's own, or its Polyak copy.
  // REQUIRES: dynamics().shared().
  const nn::HyperNetwork& consumer_hypernetwork() const;

 private:
  InferredContextMethod(const MethodConfig& config, const rl::MethodEnvironment& environment,
                        int64_t window, std::string paper_name);
  template <typename T>
  struct DynamicsLossInputs {
    T observations;               // s [B, O]
    T actions;                    // a [B, A]
    T deltas;                     // s' - s [B, O]
    std::vector<T> encoder_inputs;  // ContextEncoder::Inputs

    auto Fields() { return std::tie(observations, actions, deltas, encoder_inputs); }
  };
  template <typename T>
  struct DynamicsLossOutputs {
    T loss;
    T mse;
    T kl;                         // 0 unless probabilistic
    std::vector<T> conditioning;  // what this update's RL steps condition on

    auto Fields() { return std::tie(loss, mse, kl, conditioning); }
  };
  // The dynamics loss and what this update conditions on.
  DynamicsLossOutputs<autodiff::Var> DynamicsLoss(const DynamicsLossInputs<autodiff::Var>& in) const;
  // DynamicsLoss's inputs for `batch`, drawing the encoder's randomness from `rng`.
  DynamicsLossInputs<tensor::Tensor> MakeDynamicsInputs(const rl::TransitionBatch& batch,
                                                        Rng& rng) const;
  // The conditioning tensors for z (shared: the weights formed for it), without a gradient.
  std::vector<autodiff::Var> ConditioningOf(const autodiff::Var& z) const;

  MethodConfig config_;
  std::string paper_name_;
  Rng rng_;  // masks, subsets, Pearl's noise
  std::unique_ptr<ContextEncoder> encoder_;
  std::unique_ptr<DynamicsModel> dynamics_;
  // the Polyak copy of the model's hypernetwork, or null (consumer_hypernetwork_tau = 1)
  std::unique_ptr<nn::HyperNetwork> slow_hypernetwork_;
  nn::ParameterSet parameters_;  // "encoder.…", "dynamics.…"[, "consumer_hypernetwork.…"]
  std::unique_ptr<nn::Adam> encoder_optimizer_, dynamics_optimizer_;
  std::unique_ptr<nn::NamedStep<DynamicsLossInputs, DynamicsLossOutputs>> dynamics_step_;
  int64_t updates_ = 0;
};

}  // namespace ctxrl::contextual

#endif  // CTXRL_CONTEXTUAL_METHODS_INFERRED_CONTEXT_H_
