#include "rl/sac.h"

#include <cmath>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "autodiff/ops/ops.h"
#include "base/check.h"
#include "base/status_macros.h"
#include "nn/checkpoint.h"
#include "nn/loss_step.h"
#include "nn/polyak.h"
#include "rl/sac_config.h"

namespace ctxrl::rl {
namespace {

using autodiff::Var;
using tensor::Tensor;

constexpr double kHalfLog2Pi = 0.91893853320467274178;  // log(2 pi) / 2

// inputs of the traced losses, in order (the features come last, when the module has any)
enum CriticInput {
  kObservations,
  kActions,
  kRewards,
  kDiscounts,
  kNextObservations,
  kNextNoise,
  kCriticFeatures
};
enum PolicyInput { kPolicyObservations, kPolicyNoise, kPolicyFeatures };

// min(a, b) elementwise for [B, 1] columns, as -max(-a, -b).
Var MinimumColumns(const Var& a, const Var& b) {
  return autodiff::Neg(
      autodiff::Max(autodiff::Concat(std::vector<Var>{autodiff::Neg(a), autodiff::Neg(b)}, 1), 1,
                    /*keep_dims=*/true));
}

absl::Status CheckFinite(const char* loss, double value, int64_t update) {
  if (std::isfinite(value)) return absl::OkStatus();
  return absl::InternalError(absl::StrCat(loss, " loss is ", value, " at update ", update));
}

Var ConcatDefined(std::vector<Var> parts) {
  std::vector<Var> defined;
  for (Var& part : parts) {
    if (part.defined()) defined.push_back(std::move(part));
  }
  return defined.size() == 1 ? defined.front() : autodiff::Concat(defined, 1);
}

}  // namespace

Var SquashLogStd(const Var& raw, double log_std_min, double log_std_max) {
  const double half_range = 0.5 * (log_std_max - log_std_min);
  return autodiff::AddScalar(autodiff::MulScalar(autodiff::Tanh(raw), half_range),
                             log_std_min + half_range);
}

SquashedGaussianSample SampleSquashedGaussian(const Var& mean, const Var& log_std,
                                              const Var& noise, const std::vector<float>& scale,
                                              const std::vector<float>& bias) {
  CTXRL_CHECK(mean.shape() == log_std.shape() && mean.shape() == noise.shape())
      << "SampleSquashedGaussian: mean " << mean.ShapeString() << " log_std "
      << log_std.ShapeString() << " noise " << noise.ShapeString();
  const int64_t a = mean.dim(1);
  CTXRL_CHECK(static_cast<int64_t>(scale.size()) == a && static_cast<int64_t>(bias.size()) == a)
      << "action scale/bias sizes " << scale.size() << "/" << bias.size() << " for A = " << a;
  bool unit = true;
  for (int64_t j = 0; j < a; ++j) unit = unit && scale[j] == 1.0f && bias[j] == 0.0f;

  // reparameterisation: u = mean + std * eps
  const Var& eps = noise;
  const Var u = mean + autodiff::Exp(log_std) * eps;
  const Var y = autodiff::Tanh(u);
  // log N(u; mean, std) = -eps^2 / 2 - log std - log(2 pi) / 2, with eps an input
  const Var log_normal =
      autodiff::AddScalar(autodiff::MulScalar(autodiff::Square(eps), -0.5), -kHalfLog2Pi) -
      log_std;
  // change of variables a = tanh(u) * scale + bias: |da/du| = scale (1 - tanh(u)^2)
  Var one_minus_y2 = autodiff::AddScalar(autodiff::Neg(autodiff::Square(y)), 1.0);
  SquashedGaussianSample sample;
  if (unit) {
    sample.action = y;
  } else {
    const Var s = Var::Constant(Tensor::FromVector({a}, scale));
    const Var b = Var::Constant(Tensor::FromVector({a}, bias));
    sample.action = y * s + b;
    one_minus_y2 = one_minus_y2 * s;
  }
  const Var log_jacobian = autodiff::Log(autodiff::AddScalar(one_minus_y2, 1e-6));
  sample.log_prob = autodiff::Sum(log_normal - log_jacobian, 1, /*keep_dims=*/true);
  return sample;
}

SacLearner::SacLearner(const SacConfig& config, const SacDimensions& dims, ContextModule* context,
                       uint64_t seed)
    : config_(config),
      dims_(dims),
      context_(context != nullptr ? context : &no_context_),
      update_rng_(seed, 1),
      act_rng_(seed, 2) {
  CTXRL_CHECK(ValidateSacConfig(config).ok()) << ValidateSacConfig(config).message();
  const int o = dims.observation_dim, a = dims.action_dim, f = context_->feature_dim();
  CTXRL_CHECK(o >= 1 && a >= 1) << "SacLearner dims obs " << o << " act " << a;
  CTXRL_CHECK(static_cast<int>(dims.action_minimum.size()) == a &&
              static_cast<int>(dims.action_maximum.size()) == a)
      << "action bounds sizes " << dims.action_minimum.size() << "/" << dims.action_maximum.size()
      << " for A = " << a;
  for (int j = 0; j < a; ++j) {
    const double lo = dims.action_minimum[j], hi = dims.action_maximum[j];
    CTXRL_CHECK(std::isfinite(lo) && std::isfinite(hi) && lo < hi)
        << "action bound " << j << ": [" << lo << ", " << hi << "]";
    action_scale_.push_back(static_cast<float>((hi - lo) / 2));
    action_bias_.push_back(static_cast<float>((hi + lo) / 2));
  }
  target_entropy_ = config.has_target_entropy() ? config.target_entropy() : -a;

  // networks, initialised in CleanRL's order: actor, Q1, Q2; targets are copies
  Rng init(seed, 0);
  const std::vector<int64_t> hidden = HiddenSizes(config);
  std::vector<int64_t> trunk_sizes = {o + f};
  trunk_sizes.insert(trunk_sizes.end(), hidden.begin(), hidden.end());
  actor_trunk_ =
      std::make_unique<nn::Mlp>(trunk_sizes, init, nn::Activation::kRelu, nn::Activation::kRelu);
  mean_head_ = std::make_unique<nn::Linear>(hidden.back(), a, true, init);
  log_std_head_ = std::make_unique<nn::Linear>(hidden.back(), a, true, init);
  std::vector<int64_t> q_sizes = {o + a + f};
  q_sizes.insert(q_sizes.end(), hidden.begin(), hidden.end());
  q_sizes.push_back(1);
  q1_ = std::make_unique<nn::Mlp>(q_sizes, init);
  q2_ = std::make_unique<nn::Mlp>(q_sizes, init);
  q1_target_ = std::make_unique<nn::Mlp>(q_sizes, init);
  q2_target_ = std::make_unique<nn::Mlp>(q_sizes, init);
  nn::CopyParameters(q1_->parameters(), q1_target_->parameters());
  nn::CopyParameters(q2_->parameters(), q2_target_->parameters());
  log_alpha_ = temperature_parameters_.Add(
      "log_alpha", Tensor::Full({1}, static_cast<float>(config.initial_log_alpha())));

  actor_parameters_.Extend("trunk", actor_trunk_->parameters());
  actor_parameters_.Extend("mean", mean_head_->parameters());
  actor_parameters_.Extend("log_std", log_std_head_->parameters());
  critic_parameters_.Extend("q1", q1_->parameters());
  critic_parameters_.Extend("q2", q2_->parameters());
  target_parameters_.Extend("q1", q1_target_->parameters());
  target_parameters_.Extend("q2", q2_target_->parameters());
  checkpoint_parameters_.Extend("actor", actor_parameters_);
  checkpoint_parameters_.Extend("critic", critic_parameters_);
  checkpoint_parameters_.Extend("target_critic", target_parameters_);
  checkpoint_parameters_.Extend("temperature", temperature_parameters_);

  nn::AdamOptions options;
  options.learning_rate = config.actor_learning_rate();
  actor_optimizer_ = std::make_unique<nn::Adam>(actor_parameters_.vars(), options);
  options.learning_rate = config.critic_learning_rate();
  critic_optimizer_ = std::make_unique<nn::Adam>(critic_parameters_.vars(), options);
  options.learning_rate = config.alpha_learning_rate();
  alpha_optimizer_ = std::make_unique<nn::Adam>(std::vector<Var>{log_alpha_}, options);

  const bool compiled = config.compiled_updates();
  critic_step_ = std::make_unique<nn::LossStep>(
      [this](const std::vector<Var>& in) { return CriticLossGraph(in); }, compiled);
  actor_step_ = std::make_unique<nn::LossStep>(
      [this](const std::vector<Var>& in) { return ActorLossGraph(in); }, compiled);
  log_prob_step_ = std::make_unique<nn::LossStep>(
      [this](const std::vector<Var>& in) { return LogProbGraph(in); }, compiled);
  // alpha loss = exp(log alpha) * c, c = -(mean log pi + target entropy) an input
  temperature_input_ = Tensor::Zeros({1});
  temperature_step_ = std::make_unique<nn::LossStep>(
      [this](const std::vector<Var>& in) {
        return std::vector<Var>{autodiff::Sum(autodiff::Exp(log_alpha_) * in[0])};
      },
      compiled);
}

absl::Status SacLearner::SaveCheckpoint(const std::string& path) const {
  return nn::SaveCheckpoint(path, checkpoint_parameters_,
                            {{"actor", actor_optimizer_.get()},
                             {"critic", critic_optimizer_.get()},
                             {"temperature", alpha_optimizer_.get()}});
}

absl::Status SacLearner::LoadCheckpoint(const std::string& path) {
  return nn::LoadCheckpoint(path, checkpoint_parameters_,
                            {{"actor", actor_optimizer_.get()},
                             {"critic", critic_optimizer_.get()},
                             {"temperature", alpha_optimizer_.get()}});
}

double SacLearner::alpha() const {
  return config_.autotune_alpha() ? std::exp(static_cast<double>(log_alpha_.value()[0]))
                                  : config_.fixed_alpha();
}

SacLearner::ActorOutput SacLearner::ActorForward(const Var& observations,
                                                 const Var& features) const {
  const Var h = actor_trunk_->Forward(ConcatDefined({observations, features}));
  return {mean_head_->Forward(h),
          SquashLogStd(log_std_head_->Forward(h), config_.log_std_min(), config_.log_std_max())};
}

Var SacLearner::CriticForward(const nn::Mlp& critic, const Var& observations, const Var& actions,
                              const Var& features, bool frozen) {
  const Var x = ConcatDefined({observations, actions, features});
  if (!frozen) return critic.Forward(x);
  // the same weights as constants: the actor loss reaches the actions, not the critic
  std::vector<nn::LinearWeights<float>> weights;
  for (const nn::Linear& layer : critic.layers()) {
    weights.push_back({Var::Constant(layer.weight().value()),
                       layer.bias().defined() ? Var::Constant(layer.bias().value()) : Var()});
  }
  return nn::MlpForward(x, weights, critic.activation(), critic.output_activation());
}

Tensor SacLearner::DrawNoise(int64_t rows, Rng& rng) const {
  Tensor noise = Tensor::Empty({rows, dims_.action_dim});
  rng.FillNormal(absl::MakeSpan(noise.data(), noise.size()), 0.0f, 1.0f);
  return noise;
}

SquashedGaussianSample SacLearner::SamplePolicy(const Var& observations, const Var& features,
                                                const Var& noise) const {
  const ActorOutput out = ActorForward(observations, features);
  return SampleSquashedGaussian(out.mean, out.log_std, noise, action_scale_, action_bias_);
}

Var SacLearner::AlphaVar() const {
  if (!config_.autotune_alpha()) {
    return Var::Constant(Tensor::Full({1}, static_cast<float>(config_.fixed_alpha())));
  }
  return autodiff::Exp(autodiff::Detach(log_alpha_));  // read at every replay, no gradient
}

Var SacLearner::TdTargetGraph(const Var& rewards, const Var& discounts,
                              const Var& next_observations, const Var& next_noise,
                              const Var& features) const {
  autodiff::NoGradScope no_grad;
  // (Eq. 3) a' ~ pi(.|s'), soft value min_j Q'_j(s', a') - alpha log pi(a'|s')
  const SquashedGaussianSample next = SamplePolicy(next_observations, features, next_noise);
  const Var q = MinimumColumns(
      CriticForward(*q1_target_, next_observations, next.action, features, false),
      CriticForward(*q2_target_, next_observations, next.action, features, false));
  const Var soft_value = q - next.log_prob * AlphaVar();
  // the env discount: 0 ends the target at a terminal state, 1 bootstraps a truncation
  return rewards + autodiff::MulScalar(discounts * soft_value, config_.discount());
}

std::vector<Var> SacLearner::CriticLossGraph(const std::vector<Var>& in) const {
  const Var features = in.size() > kCriticFeatures ? in[kCriticFeatures] : Var();
  const Var y = TdTargetGraph(in[kRewards], in[kDiscounts], in[kNextObservations], in[kNextNoise],
                              features);
  const Var q1 = CriticForward(*q1_, in[kObservations], in[kActions], features, false);
  const Var q2 = CriticForward(*q2_, in[kObservations], in[kActions], features, false);
  return {autodiff::Mse(q1, y) + autodiff::Mse(q2, y), autodiff::Mean(q1), autodiff::Mean(y)};
}

std::vector<Var> SacLearner::ActorLossGraph(const std::vector<Var>& in) const {
  const Var features = in.size() > kPolicyFeatures ? in[kPolicyFeatures] : Var();
  const Var& observations = in[kPolicyObservations];
  const SquashedGaussianSample pi = SamplePolicy(observations, features, in[kPolicyNoise]);
  const Var q = MinimumColumns(CriticForward(*q1_, observations, pi.action, features, true),
                               CriticForward(*q2_, observations, pi.action, features, true));
  return {autodiff::Mean(pi.log_prob * AlphaVar() - q), autodiff::Mean(pi.log_prob)};
}

std::vector<Var> SacLearner::LogProbGraph(const std::vector<Var>& in) const {
  autodiff::NoGradScope no_grad;
  const Var features = in.size() > kPolicyFeatures ? in[kPolicyFeatures] : Var();
  return {autodiff::Mean(
      SamplePolicy(in[kPolicyObservations], features, in[kPolicyNoise]).log_prob)};
}

Tensor SacLearner::TdTarget(const TransitionBatch& batch) {
  Var features = context_->Features(batch, /*training=*/true);
  if (features.defined()) features = autodiff::Detach(features);
  const Tensor noise = DrawNoise(batch.size(), update_rng_);
  autodiff::NoGradScope no_grad;
  return TdTargetGraph(Var::Constant(batch.rewards), Var::Constant(batch.discounts),
                       Var::Constant(batch.next_observations), Var::Constant(noise), features)
      .value();
}

absl::StatusOr<SacMetrics> SacLearner::Update(const TransitionBatch& batch) {
  const int64_t b = batch.size();
  const tensor::Shape column({b, 1});
  CTXRL_CHECK(batch.observations.rank() == 2 &&
              batch.observations.dim(1) == dims_.observation_dim && batch.actions.dim(0) == b &&
              batch.actions.dim(1) == dims_.action_dim && batch.rewards.shape() == column &&
              batch.discounts.shape() == column &&
              batch.next_observations.shape() == batch.observations.shape())
      << "SacLearner::Update batch: observations " << batch.observations.ShapeString()
      << " actions " << batch.actions.ShapeString() << " rewards " << batch.rewards.ShapeString()
      << " discounts " << batch.discounts.ShapeString();
  SacMetrics metrics;
  metrics.update = updates_;

  // the context module's own loss (dynamics model, KL, ...); nothing for DR
  CTXRL_ASSIGN_OR_RETURN(metrics.context_loss, context_->Update(batch));
  CTXRL_RETURN_IF_ERROR(CheckFinite("context", metrics.context_loss, updates_));
  Var features = context_->Features(batch, /*training=*/true);
  if (features.defined()) features = autodiff::Detach(features);  // no RL gradient (§11.7)

  // inputs of the three losses, in persistent buffers (a compiled update allocates nothing)
  if (!next_noise_.defined() || next_noise_.dim(0) != b) {
    next_noise_ = Tensor::Empty({b, dims_.action_dim});
    policy_noise_ = Tensor::Empty({b, dims_.action_dim});
  }
  auto fill_noise = [&](const Tensor& noise) {
    update_rng_.FillNormal(absl::MakeSpan(noise.data(), noise.size()), 0.0f, 1.0f);
  };
  const size_t with_features = features.defined() ? 1 : 0;
  critic_inputs_.resize(kCriticFeatures + with_features);
  policy_inputs_.resize(kPolicyFeatures + with_features);
  if (features.defined()) {
    critic_inputs_[kCriticFeatures] = features.value();
    policy_inputs_[kPolicyFeatures] = features.value();
  }

  // (1) + (2) critic step on both critics, towards the soft TD target of a' ~ pi(s')
  fill_noise(next_noise_);
  critic_inputs_[kObservations] = batch.observations;
  critic_inputs_[kActions] = batch.actions;
  critic_inputs_[kRewards] = batch.rewards;
  critic_inputs_[kDiscounts] = batch.discounts;
  critic_inputs_[kNextObservations] = batch.next_observations;
  critic_inputs_[kNextNoise] = next_noise_;
  const absl::Span<const double> critic = critic_step_->Evaluate(critic_inputs_);
  metrics.critic_loss = critic[0];
  CTXRL_RETURN_IF_ERROR(CheckFinite("critic", metrics.critic_loss, updates_));
  metrics.q1 = critic[1];
  metrics.target = critic[2];
  critic_step_->Apply(*critic_optimizer_);

  // (3) delayed policy update, compensated by policy_frequency actor steps (CleanRL)
  if (updates_ % config_.policy_frequency() == 0) {
    metrics.actor_updated = true;
    policy_inputs_[kPolicyObservations] = batch.observations;
    policy_inputs_[kPolicyNoise] = policy_noise_;
    for (int i = 0; i < config_.policy_frequency(); ++i) {
      fill_noise(policy_noise_);
      const absl::Span<const double> actor = actor_step_->Evaluate(policy_inputs_);
      metrics.actor_loss = actor[0];
      CTXRL_RETURN_IF_ERROR(CheckFinite("actor", metrics.actor_loss, updates_));
      metrics.entropy = -actor[1];
      actor_step_->Apply(*actor_optimizer_);

      if (config_.autotune_alpha()) {
        // temperature step on a fresh no-grad sample: -mean(alpha (log pi + target entropy))
        fill_noise(policy_noise_);
        const double mean_log_prob = log_prob_step_->Evaluate(policy_inputs_)[0];
        temperature_input_[0] = static_cast<float>(-(mean_log_prob + target_entropy_));
        metrics.alpha_loss = temperature_step_->Evaluate({&temperature_input_, 1})[0];
        CTXRL_RETURN_IF_ERROR(CheckFinite("temperature", metrics.alpha_loss, updates_));
        temperature_step_->Apply(*alpha_optimizer_);
      }
    }
  }

  // (4) Polyak averaging of the target critics
  if (updates_ % config_.target_network_frequency() == 0) {
    nn::PolyakUpdate(q1_->parameters(), q1_target_->parameters(), config_.tau());
    nn::PolyakUpdate(q2_->parameters(), q2_target_->parameters(), config_.tau());
  }
  metrics.alpha = alpha();
  ++updates_;
  return metrics;
}

Tensor SacLearner::Act(const TransitionBatch& inputs, bool deterministic) {
  CTXRL_CHECK(inputs.observations.rank() == 2 &&
              inputs.observations.dim(1) == dims_.observation_dim)
      << "SacLearner::Act observations " << inputs.observations.ShapeString();
  autodiff::NoGradScope no_grad;
  const Var observations = Var::Constant(inputs.observations);
  // acting while collecting uses the module's training-time behaviour (notes §2.4)
  const Var features = context_->Features(inputs, /*training=*/!deterministic);
  if (!deterministic) {
    const Var noise = Var::Constant(DrawNoise(inputs.observations.dim(0), act_rng_));
    return SamplePolicy(observations, features, noise).action.value();
  }
  const ActorOutput out = ActorForward(observations, features);
  Tensor action = autodiff::Tanh(out.mean).value().Clone();
  const int64_t a = dims_.action_dim;
  for (int64_t i = 0; i < action.size(); ++i) {
    action[i] = action[i] * action_scale_[i % a] + action_bias_[i % a];
  }
  return action;
}

}  // namespace ctxrl::rl
