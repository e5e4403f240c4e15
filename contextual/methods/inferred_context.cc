#include "contextual/methods/inferred_context.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "autodiff/ops/ops.h"
#include "base/status_macros.h"
#include "contextual/method_config.h"
#include "contextual/method_registry.h"
#include "envs/context_sets.h"
#include "nn/adapter.h"
#include "nn/polyak.h"
#include "rl/check_finite.h"

namespace ctxrl::contextual {
namespace {

using autodiff::Constants;
using autodiff::Var;
using tensor::Tensor;

}  // namespace

int DefaultWindow(absl::string_view env) {
  return envs::IsMujocoEnv(env) ? 128 : 24;
}

absl::StatusOr<std::unique_ptr<InferredContextMethod>> InferredContextMethod::Create(
    const MethodConfig& config, const rl::MethodEnvironment& environment, std::string paper_name) {
  const EncoderConfig& encoder = config.encoder();
  const int64_t window = encoder.window() > 0 ? encoder.window() : DefaultWindow(environment.env);
  const int64_t subset =
      static_cast<int64_t>(encoder.subset_fraction() * static_cast<double>(window));
  if (subset < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("MethodConfig.encoder.subset_fraction = ", encoder.subset_fraction(),
                     " keeps int(", encoder.subset_fraction(), " · ", window,
                     ") = 0 tokens of the window K = ", window, "; expected at least 1"));
  }
  if (config.context_use() == CONTEXT_USE_SHARED_HYPERNETWORK) {
    const int64_t sac_width = *environment.sac.hidden_sizes().rbegin();
    const int64_t width = DynamicsHiddenSizes(config.dynamics()).back();
    if (width != sac_width) {
      return absl::InvalidArgumentError(
          absl::StrCat("MethodConfig.dynamics.hidden_sizes ends in ", width,
                       "; expected SacConfig.hidden_sizes' ", sac_width,
                       ": actor and critics apply the dynamics model's adapter weights"));
    }
    if (config.adapter().bottleneck() > width) {
      return absl::InvalidArgumentError(
          absl::StrCat("MethodConfig.adapter.bottleneck = ", config.adapter().bottleneck(),
                       "; expected <= the trunk width ", width));
    }
  }
  return std::unique_ptr<InferredContextMethod>(
      new InferredContextMethod(config, environment, window, std::move(paper_name)));
}

InferredContextMethod::InferredContextMethod(const MethodConfig& config,
                                             const rl::MethodEnvironment& environment,
                                             int64_t window, std::string paper_name)
    : config_(config), paper_name_(std::move(paper_name)), rng_(environment.seed, 17) {
  // its own stream: SAC's networks draw the same weights as without the method
  Rng init(environment.seed, 16);
  encoder_ = std::make_unique<ContextEncoder>(config.encoder(), environment.observation_dim,
                                              environment.action_dim, window, init);
  dynamics_ = std::make_unique<DynamicsModel>(config, environment.observation_dim,
                                              environment.action_dim, encoder_->z_dim(), init);
  parameters_.Extend("encoder", encoder_->parameters());
  parameters_.Extend("dynamics", dynamics_->parameters());
  if (dynamics_->shared() && config.dynamics().consumer_hypernetwork_tau() < 1) {
    const nn::HyperNetwork& own = dynamics_->hypernetwork();
    Rng unused(environment.seed, 18);  // the values are copied over at once
    slow_hypernetwork_ = std::make_unique<nn::HyperNetwork>(
        own.mlp().in_features(), own.targets(), unused, HypernetworkHiddenSizes(config.adapter()));
    nn::CopyParameters(own.parameters(), slow_hypernetwork_->parameters());
    parameters_.Extend("consumer_hypernetwork", slow_hypernetwork_->parameters());
  }
  nn::AdamOptions options;
  options.learning_rate = config.encoder().learning_rate();
  encoder_optimizer_ = std::make_unique<nn::Adam>(encoder_->parameters().vars(), options);
  options.learning_rate = config.dynamics().learning_rate();
  dynamics_optimizer_ = std::make_unique<nn::Adam>(dynamics_->parameters().vars(), options);
  dynamics_step_ = std::make_unique<nn::NamedStep<DynamicsLossInputs, DynamicsLossOutputs>>(
      [this](const DynamicsLossInputs<Var>& in) { return DynamicsLoss(in); },
      environment.compiled_updates);
}

rl::ConditioningSpec InferredContextMethod::spec() const {
  rl::ConditioningSpec spec;
  spec.window = static_cast<int>(encoder_->window());
  if (dynamics_->shared()) {
    spec.adapter = true;
  } else {
    spec.feature_dim = static_cast<int>(encoder_->z_dim());
  }
  return spec;
}

const nn::HyperNetwork& InferredContextMethod::consumer_hypernetwork() const {
  return slow_hypernetwork_ != nullptr ? *slow_hypernetwork_ : dynamics_->hypernetwork();
}

std::vector<Var> InferredContextMethod::ConditioningOf(const Var& z) const {
  autodiff::NoGradScope no_grad;
  if (!dynamics_->shared()) return {autodiff::Detach(z)};
  // formed once here for every RL network, with W2 transposed for the readers (nn/adapter.h)
  return nn::FormAdapterWeights(consumer_hypernetwork().Factored(z)).tensors;
}

InferredContextMethod::DynamicsLossInputs<Tensor> InferredContextMethod::MakeDynamicsInputs(
    const rl::TransitionBatch& batch, Rng& rng) const {
  DynamicsLossInputs<Tensor> in;
  in.encoder_inputs = encoder_->Inputs(batch, /*training=*/true, rng);
  in.deltas = Tensor::Empty(batch.observations.shape());
  for (int64_t i = 0; i < in.deltas.size(); ++i) {
    in.deltas[i] = batch.next_observations[i] - batch.observations[i];
  }
  in.observations = batch.observations;
  in.actions = batch.actions;
  return in;
}

InferredContextMethod::DynamicsLossOutputs<Var> InferredContextMethod::DynamicsLoss(
    const DynamicsLossInputs<Var>& in) const {
  const ContextEncoder::Encoding encoding = encoder_->Forward(in.encoder_inputs, /*training=*/true);
  // the RL networks' conditioning, formed first: with the shared hypernetwork the dynamics
  // model's adapter reads the same formed weights in its forward (DynamicsModel::Predict),
  // unless they are the slow copy's
  DynamicsLossOutputs<Var> out;
  out.conditioning = ConditioningOf(encoding.z);
  nn::GeneratedWeights<float> formed;
  if (dynamics_->shared() && slow_hypernetwork_ == nullptr) {
    formed.names = nn::FormedAdapterNames();
    formed.tensors = out.conditioning;
  }
  out.mse = dynamics_->Loss(in.observations, in.actions, encoding.z, in.deltas, formed);
  out.loss = out.mse;
  out.kl = Var::Constant(Tensor::Zeros({1}));
  if (encoder_->probabilistic()) {
    // the KL enters multiplicatively, L · (1 + β·KL) (the reference's form)
    out.kl = GaussianKlToStandardNormal(encoding.mean, encoding.variance);
    out.loss = out.mse * autodiff::AddScalar(
                             autodiff::MulScalar(out.kl, config_.encoder().kl_weight()), 1.0);
  }
  return out;
}

absl::StatusOr<rl::MethodUpdate> InferredContextMethod::Update(const rl::TransitionBatch& batch) {
  const DynamicsLossOutputs<Tensor>& out = dynamics_step_->Run(MakeDynamicsInputs(batch, rng_));
  const double loss = out.loss[0];
  CTXRL_RETURN_IF_ERROR(rl::CheckFinite("dynamics loss", loss, updates_));
  rl::MethodUpdate update;
  update.loss = loss;
  // the conditioning outputs stay valid until the next Run, after this update's RL steps
  update.conditioning_inputs = out.conditioning;
  update.step_pending = true;
  update.conditioning_kept = dynamics_step_->compiled();
  ++updates_;
  return update;
}

void InferredContextMethod::ApplyUpdate() {
  // Apply keeps the outputs, so the conditioning inputs stay valid meanwhile
  nn::Adam* const optimizers[] = {encoder_optimizer_.get(), dynamics_optimizer_.get()};
  dynamics_step_->Apply(optimizers);
  if (slow_hypernetwork_ != nullptr) {
    nn::PolyakUpdate(dynamics_->hypernetwork().parameters(), slow_hypernetwork_->parameters(),
                     config_.dynamics().consumer_hypernetwork_tau());
  }
}

std::vector<Tensor> InferredContextMethod::ConditioningInputs(const rl::TransitionBatch& batch,
                                                              bool training) {
  autodiff::NoGradScope no_grad;
  const Var z = encoder_->Forward(Constants(encoder_->Inputs(batch, training, rng_)), training).z;
  std::vector<Tensor> tensors;
  for (const Var& c : ConditioningOf(z)) tensors.push_back(c.value());
  return tensors;
}

rl::Conditioning InferredContextMethod::Condition(rl::SacNetwork /*network*/,
                                                  absl::Span<const Var> inputs) const {
  if (!dynamics_->shared()) return {inputs[0], {}};
  nn::GeneratedWeights<float> weights;
  weights.names = nn::FormedAdapterNames();
  weights.tensors.assign(inputs.begin(), inputs.end());
  return {Var(), weights};
}

std::vector<std::pair<std::string, nn::Adam*>> InferredContextMethod::OwnOptimizers() {
  return {{"encoder", encoder_optimizer_.get()}, {"dynamics", dynamics_optimizer_.get()}};
}

std::vector<std::string> InferredContextMethod::OwnLossReach(const rl::TransitionBatch& batch) {
  Rng rng(0, 0);  // the method's own stream stays untouched
  const DynamicsLossInputs<Tensor> inputs = MakeDynamicsInputs(batch, rng);
  DynamicsLossInputs<Var> constants;
  constants.observations = Var::Constant(inputs.observations);
  constants.actions = Var::Constant(inputs.actions);
  constants.deltas = Var::Constant(inputs.deltas);
  constants.encoder_inputs = Constants(inputs.encoder_inputs);
  const Var loss = DynamicsLoss(constants).loss;
  parameters_.ZeroGrad();
  loss.Backward();
  const std::vector<std::string> names = parameters_.NamesWithGradient();
  parameters_.ZeroGrad();
  return names;
}

Tensor InferredContextMethod::Representation(const rl::TransitionBatch& batch) {
  autodiff::NoGradScope no_grad;
  return encoder_->Forward(Constants(encoder_->Inputs(batch, /*training=*/false, rng_)), false)
      .z.value();
}

namespace {

absl::StatusOr<std::unique_ptr<rl::ContextMethod>> MakeInferred(
    const MethodConfig& config, const rl::MethodEnvironment& environment,
    const std::string& paper_name) {
  return InferredContextMethod::Create(config, environment, paper_name);
}

// one class for the family: each name's preset (contextual/presets/<name>.pbtxt) sets its variant
const MethodRegistration kDma("dma", "DMA", /*table_column=*/5, &MakeInferred);
const MethodRegistration kDmaPearl("dma_pearl", "DMA-Pearl", /*table_column=*/6, &MakeInferred);
const MethodRegistration kDmaStar("dma_star", "DMA*", /*table_column=*/7, &MakeInferred);
const MethodRegistration kDmaStarSh("dma_star_sh", "DMA*-SH", /*table_column=*/8, &MakeInferred);

}  // namespace
}  // namespace ctxrl::contextual
