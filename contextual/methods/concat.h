// File: contextual/methods/concat.h
//
// Concat (paper §5.2, Table 2's "Concat"): the context-aware baseline that appends the
// explicit context, scaled (contextual/explicit_context.h), to the first-layer input of the
// actor and of both critics and their targets. No own loss, no parameters of its own: SAC's
// networks are simply wider by the context's width.
#ifndef CTXRL_CONTEXTUAL_METHODS_CONCAT_H_
#define CTXRL_CONTEXTUAL_METHODS_CONCAT_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "contextual/explicit_context.h"
#include "contextual/method_config.pb.h"
#include "rl/context_method.h"

namespace ctxrl::contextual {

class ConcatMethod final : public rl::ContextMethod {
 public:
  // FailedPrecondition if the env has no explicit context.
  static absl::StatusOr<std::unique_ptr<ConcatMethod>> Create(
      const MethodConfig& config, const rl::MethodEnvironment& environment);

  std::string name() const override { return "Concat"; }
  rl::ConditioningSpec spec() const override;
  // {the scaled contexts [B, C]}.
  std::vector<tensor::Tensor> ConditioningInputs(const rl::TransitionBatch& batch,
                                                 bool training) override;
  absl::StatusOr<rl::MethodUpdate> Update(const rl::TransitionBatch& batch) override;
  // features = the scaled contexts, for every network.
  rl::Conditioning Condition(rl::SacNetwork network,
                             absl::Span<const autodiff::Var> inputs) const override;

 private:
  explicit ConcatMethod(ExplicitContext context) : context_(std::move(context)) {}
  ExplicitContext context_;
};

}  // namespace ctxrl::contextual

#endif  // CTXRL_CONTEXTUAL_METHODS_CONCAT_H_
