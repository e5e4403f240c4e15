#include "contextual/methods/decision_adapter.h"

#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "base/rng.h"
#include "contextual/method_config.h"
#include "contextual/method_registry.h"
#include "nn/adapter.h"

namespace ctxrl::contextual {

absl::StatusOr<std::unique_ptr<DecisionAdapterMethod>> DecisionAdapterMethod::Create(
    const MethodConfig& config, const rl::MethodEnvironment& environment) {
  if (environment.context.empty()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "method da needs an explicit context; env '", environment.env, "' has none"));
  }
  const int64_t width = *environment.sac.hidden_sizes().rbegin();
  if (config.adapter().bottleneck() > width) {
    return absl::InvalidArgumentError(
        absl::StrCat("MethodConfig.adapter.bottleneck = ", config.adapter().bottleneck(),
                     "; expected <= the trunk width ", width, " (SacConfig.hidden_sizes)"));
  }
  return std::unique_ptr<DecisionAdapterMethod>(new DecisionAdapterMethod(
      ExplicitContext(environment.context, config.context_scaling()), config.adapter(), width,
      environment.seed));
}

DecisionAdapterMethod::DecisionAdapterMethod(ExplicitContext context,
                                             const AdapterConfig& adapter, int64_t width,
                                             uint64_t seed)
    : context_(std::move(context)) {
  // its own stream: SAC's networks draw the same weights as without the method
  Rng init(seed, 16);
  for (int n = 0; n < 5; ++n) {
    hypernetworks_.push_back(std::make_unique<nn::HyperNetwork>(
        context_.dim(), nn::AdapterParameterShapes(width, adapter.bottleneck()), init,
        HypernetworkHiddenSizes(adapter)));
  }
}

rl::ConditioningSpec DecisionAdapterMethod::spec() const {
  rl::ConditioningSpec spec;
  spec.adapter = true;
  return spec;
}

std::vector<tensor::Tensor> DecisionAdapterMethod::ConditioningInputs(
    const rl::TransitionBatch& batch, bool /*training*/) {
  return {context_.Scale(SharedRowBlocks(batch.contexts))};
}

absl::StatusOr<rl::MethodUpdate> DecisionAdapterMethod::Update(const rl::TransitionBatch& batch) {
  return rl::MethodUpdate{0.0, ConditioningInputs(batch, /*training=*/true)};
}

const nn::HyperNetwork& DecisionAdapterMethod::Hypernetwork(rl::SacNetwork network) const {
  return *hypernetworks_[static_cast<size_t>(network)];
}

rl::Conditioning DecisionAdapterMethod::Condition(rl::SacNetwork network,
                                                  absl::Span<const autodiff::Var> inputs) const {
  return {autodiff::Var(), Hypernetwork(network).Forward(inputs[0])};
}

const nn::ParameterSet& DecisionAdapterMethod::RlParameters(rl::SacNetwork network) const {
  return Hypernetwork(network).parameters();
}

namespace {

absl::StatusOr<std::unique_ptr<rl::ContextMethod>> MakeDecisionAdapter(
    const MethodConfig& config, const rl::MethodEnvironment& environment,
    const std::string& /*paper_name*/) {
  return DecisionAdapterMethod::Create(config, environment);
}

const MethodRegistration kDecisionAdapter("da", "DA", /*table_column=*/4, &MakeDecisionAdapter);

}  // namespace
}  // namespace ctxrl::contextual
