#include "rl/amago/amago_losses.h"

#include "autodiff/ops/ops.h"
#include "base/check.h"
#include "rl/amago/two_hot.h"

namespace ctxrl::rl::amago {
namespace {

using autodiff::Var;

// States of transition t ([R, D]) from s [B, T, D]: steps 0..L-1 (offset 0) or 1..L (1).
Var Transitions(const Var& s, int64_t offset) {
  const int64_t b = s.dim(0), l = s.dim(1) - 1, d = s.dim(2);
  return autodiff::Reshape(autodiff::Slice(s, 1, offset, l), {b * l, d});
}

// Raw values [C, R, M] of critic outputs [C, R, M, out] (see the header).
Var RawValues(const Var& outputs, const AmagoNetworks& networks, const AmagoConfig& config) {
  const int64_t c = outputs.dim(0), r = outputs.dim(1), m = outputs.dim(2);
  Var value = outputs;
  if (config.critic_kind() == CRITIC_KIND_TWO_HOT) {
    value = SymexpVar(TwoHotExpectation(outputs, Var::Constant(networks.bin_centres)));
  }
  return autodiff::Reshape(value, {c, r, m});
}

// Gamma features tiled for `k` sampled actions per discount: [k * G, 1].
Var TiledGammas(const AmagoNetworks& networks, int64_t k) {
  const int64_t g = networks.gamma_features.dim(0);
  if (k == 1) return Var::Constant(networks.gamma_features);
  tensor::Tensor tiled = tensor::Tensor::Empty({k * g, 1});
  for (int64_t i = 0; i < k * g; ++i) tiled[i] = networks.gamma_features[i % g];
  return Var::Constant(tiled);
}

// mean over the k samples of raw values [C, R, k * G] -> [C, R, G]
Var MeanOverSamples(const Var& values, int64_t k) {
  const int64_t c = values.dim(0), r = values.dim(1), g = values.dim(2) / k;
  return autodiff::Mean(autodiff::Reshape(values, {c, r, k, g}), 2);
}

}  // namespace

ValueOutputs<Var> ValueGraph(const AmagoNetworks& networks, const AmagoConfig& config,
                             const ValueInputs<Var>& v) {
  autodiff::NoGradScope no_grad;
  const Var s = networks.backbone->Forward(v.inputs, v.keep);
  const Var current = Transitions(s, 0), next = Transitions(s, 1);
  const Var gammas = Var::Constant(networks.gamma_features);
  const Var q_buffer =
      RawValues(networks.critics->Forward(current, v.actions, gammas), networks, config);
  // V(s_t): K actions from the online actor, mean over them and over the ensemble
  const int64_t kv = v.value_noise.dim(1), kt = v.target_noise.dim(1);
  const Var sampled = SampleTanhGaussian(networks.actor->Forward(current), v.value_noise);
  const Var q_sampled = RawValues(
      networks.critics->Forward(current, sampled, TiledGammas(networks, kv)), networks, config);
  const Var value = autodiff::Mean(MeanOverSamples(q_sampled, kv), 0);
  // Q'(s_{t+1}, a'): the target actor and target critics on the next step
  const Var next_actions =
      SampleTanhGaussian(networks.target_actor->Forward(next), v.target_noise);
  const Var q_next = MeanOverSamples(
      RawValues(networks.target_critics->Forward(next, next_actions, TiledGammas(networks, kt)),
                networks, config),
      kt);
  return {q_buffer, value, q_next};
}

LossOutputs<Var> LossGraph(const AmagoNetworks& networks, const AmagoConfig& config,
                           const LossInputs<Var>& v) {
  const Var s = networks.backbone->Forward(v.inputs, v.keep);
  const Var current = Transitions(s, 0);
  const GaussianHeads<float> heads = networks.actor->Forward(current);

  // filtered behaviour cloning: -f(A) log pi(a_buffer | s), masked mean in the weights
  const Var log_prob = TanhGaussianLogProb(heads, v.pre_tanh, v.log_jacobian);
  const Var actor = autodiff::Neg(autodiff::Sum(v.actor_weights * log_prob));

  // critic: every member, every discount, against this update's targets
  const Var outputs =
      networks.critics->Forward(current, v.actions, Var::Constant(networks.gamma_features));
  const int64_t c = outputs.dim(0), r = outputs.dim(1), g = outputs.dim(2);
  Var per_element;  // [C, R, G]
  if (config.critic_kind() == CRITIC_KIND_TWO_HOT) {
    per_element = autodiff::Reshape(TwoHotCrossEntropy(outputs, v.critic_targets), {c, r, g});
  } else {
    per_element = autodiff::Reshape(
        autodiff::Square(outputs * v.popart_w + v.popart_b - v.critic_targets), {c, r, g});
  }
  const Var critic = autodiff::Sum(per_element * v.critic_weights);
  Var total = actor + critic * config.critic_loss_weight();

  // DPG: -PopArt(min_c Q_c(sg(s), a ~ pi(s))) through the sampled actions only
  if (config.online_coeff() > 0) {
    const int64_t k = v.dpg_noise.dim(1);
    const Var actions = SampleTanhGaussian(heads, v.dpg_noise);
    const Var q = MeanOverSamples(
        RawValues(networks.critics->Forward(autodiff::Detach(current), actions,
                                            TiledGammas(networks, k), /*frozen=*/true),
                  networks, config),
        k);
    const Var least = autodiff::Reshape(autodiff::Min(q, 0), {r, g, 1});
    const Var normalised = config.critic_kind() == CRITIC_KIND_SCALAR_POPART
                               ? least * v.popart_w + v.popart_b
                               : (least - v.popart_mu) / v.popart_sigma;
    const Var dpg = autodiff::Neg(autodiff::Sum(v.dpg_weights * normalised));
    return {total + dpg, actor, critic, dpg};
  }
  return {total, actor, critic, Var::Constant(tensor::Tensor::Zeros(tensor::Shape()))};
}

ActingOutputs<Var> ActingGraph(const AmagoNetworks& networks, const ActingInputs<Var>& in) {
  autodiff::NoGradScope no_grad;
  const Var s = networks.backbone->ForwardLast(in.inputs, in.keep);
  const GaussianHeads<float> heads = networks.actor->Forward(s);
  const int64_t n = s.dim(0), g = heads.mean.dim(1), a = heads.mean.dim(2);
  return {autodiff::Reshape(autodiff::Slice(heads.mean, 1, g - 1, 1), {n, a}),
          autodiff::Reshape(autodiff::Slice(heads.log_std, 1, g - 1, 1), {n, a})};
}

}  // namespace ctxrl::rl::amago
