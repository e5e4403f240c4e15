// File: contextual/methods/decision_adapter.h
//
// Decision Adapter (DA; Beukman et al. 2023) as the paper runs it (Table 2's "DA", the
// reference's aware_hypernet; docs/methods.md): the actor, Q1 and Q2 each own a hypernetwork
// that maps the scaled explicit context c to the weights of the adapter after that network's
// trunk,
//   W_n = hnet_n(c): c → 64 → 64 → (W1, b1, W2, b2),   h ← ReLU(h + W2·ReLU(W1·h + b1) + b2),
// trained by that network's own RL loss; the target critics hold Polyak copies of Q1's and
// Q2's hypernetworks. Rows that share a context share generated weights: a stratified replay
// batch generates 20 sets, not 240 (the same numbers, nn/adapter.h).
//
// Beukman et al.'s own placement differs (the adapter before the last layer only, the actor's
// log-std head bypassing it, a ReLU inside the adapter before the skip and none after, a
// chunked hypernetwork): docs/methods.md says how; this class implements the paper's.
#ifndef CTXRL_CONTEXTUAL_METHODS_DECISION_ADAPTER_H_
#define CTXRL_CONTEXTUAL_METHODS_DECISION_ADAPTER_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "contextual/explicit_context.h"
#include "contextual/method_config.pb.h"
#include "nn/hypernetwork.h"
#include "rl/context_method.h"

namespace ctxrl::contextual {

class DecisionAdapterMethod final : public rl::ContextMethod {
 public:
  // FailedPrecondition if the env has no explicit context; InvalidArgument if the adapter's
  // bottleneck is wider than SAC's trunk.
  static absl::StatusOr<std::unique_ptr<DecisionAdapterMethod>> Create(
      const MethodConfig& config, const rl::MethodEnvironment& environment);

  std::string name() const override { return "DA"; }
  rl::ConditioningSpec spec() const override;
  // {the scaled contexts of the batch's shared row blocks, [g, C]} (SharedRowBlocks).
  std::vector<tensor::Tensor> ConditioningInputs(const rl::TransitionBatch& batch,
                                                 bool training) override;
  absl::StatusOr<rl::MethodUpdate> Update(const rl::TransitionBatch& batch) override;
  // adapter = network's hypernetwork applied to the block contexts.
  rl::Conditioning Condition(rl::SacNetwork network,
                             absl::Span<const autodiff::Var> inputs) const override;
  const nn::ParameterSet& RlParameters(rl::SacNetwork network) const override;

 private:
  DecisionAdapterMethod(ExplicitContext context, const AdapterConfig& adapter, int64_t width,
                        uint64_t seed);
  const nn::HyperNetwork& Hypernetwork(rl::SacNetwork network) const;

  ExplicitContext context_;
  // actor, Q1, Q2, Q1', Q2' (SacNetwork order)
  std::vector<std::unique_ptr<nn::HyperNetwork>> hypernetworks_;
};

}  // namespace ctxrl::contextual

#endif  // CTXRL_CONTEXTUAL_METHODS_DECISION_ADAPTER_H_
