#include "contextual/methods/concat.h"

#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "contextual/method_registry.h"

namespace ctxrl::contextual {

absl::StatusOr<std::unique_ptr<ConcatMethod>> ConcatMethod::Create(
    const MethodConfig& config, const rl::MethodEnvironment& environment) {
  if (environment.context.empty()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "method concat needs an explicit context; env '", environment.env, "' has none"));
  }
  return std::unique_ptr<ConcatMethod>(
      new ConcatMethod(ExplicitContext(environment.context, config.context_scaling())));
}

rl::ConditioningSpec ConcatMethod::spec() const {
  rl::ConditioningSpec spec;
  spec.feature_dim = static_cast<int>(context_.dim());
  return spec;
}

std::vector<tensor::Tensor> ConcatMethod::ConditioningInputs(const rl::TransitionBatch& batch,
                                                             bool /*training*/) {
  return {context_.Scale(batch.contexts)};
}

absl::StatusOr<rl::MethodUpdate> ConcatMethod::Update(const rl::TransitionBatch& batch) {
  return rl::MethodUpdate{0.0, ConditioningInputs(batch, /*training=*/true)};
}

rl::Conditioning ConcatMethod::Condition(rl::SacNetwork /*network*/,
                                         absl::Span<const autodiff::Var> inputs) const {
  return {inputs[0], {}};
}

namespace {

absl::StatusOr<std::unique_ptr<rl::ContextMethod>> MakeConcat(
    const MethodConfig& config, const rl::MethodEnvironment& environment,
    const std::string& /*paper_name*/) {
  return ConcatMethod::Create(config, environment);
}

const MethodRegistration kConcat("concat", "Concat", /*table_column=*/3, &MakeConcat);

}  // namespace
}  // namespace ctxrl::contextual
