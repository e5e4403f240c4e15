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
#include "tensor/gemm.h"

namespace ctxrl::rl {
namespace {

using autodiff::Var;
using tensor::Tensor;

constexpr double kHalfLog2Pi = 0.91893853320467274178;  // log(2 pi) / 2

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

// The critic loss's inputs by name. Flatten() gives the order the traced function receives
// them in and Unflatten() reads them back. (The method's conditioning is not among them: the
// losses read it from the learner's conditioning buffers, shared by all three.)
struct SacLearner::CriticLossInputs {
  template <typename T>
  struct Named {
    T observations, actions, rewards, discounts, next_observations, next_noise;

    void Flatten(std::vector<T>& out) const {
      out.assign({observations, actions, rewards, discounts, next_observations, next_noise});
    }
    static Named Unflatten(const std::vector<T>& in) {
      return {in[0], in[1], in[2], in[3], in[4], in[5]};
    }
  };
};

// The TD target's three steps' inputs (a' ~ pi(s'); a target critic's Q(s', a'); y from
// both), and one critic's loss inputs (the target y given), by name, as CriticLossInputs: the
// critic step side by side (CriticStepsSideBySide).
struct SacLearner::NextActionInputs {
  template <typename T>
  struct Named {
    T next_observations, next_noise;

    void Flatten(std::vector<T>& out) const { out.assign({next_observations, next_noise}); }
    static Named Unflatten(const std::vector<T>& in) { return {in[0], in[1]}; }
  };
};
struct SacLearner::TargetQInputs {
  template <typename T>
  struct Named {
    T next_observations, next_actions;

    void Flatten(std::vector<T>& out) const { out.assign({next_observations, next_actions}); }
    static Named Unflatten(const std::vector<T>& in) { return {in[0], in[1]}; }
  };
};
struct SacLearner::SoftTargetInputs {
  template <typename T>
  struct Named {
    T rewards, discounts, q1, q2, next_log_prob;

    void Flatten(std::vector<T>& out) const {
      out.assign({rewards, discounts, q1, q2, next_log_prob});
    }
    static Named Unflatten(const std::vector<T>& in) {
      return {in[0], in[1], in[2], in[3], in[4]};
    }
  };
};
struct SacLearner::OneCriticLossInputs {
  template <typename T>
  struct Named {
    T observations, actions, targets;

    void Flatten(std::vector<T>& out) const { out.assign({observations, actions, targets}); }
    static Named Unflatten(const std::vector<T>& in) { return {in[0], in[1], in[2]}; }
  };
};

// The actor and log-probability losses' inputs by name, as CriticLossInputs.
struct SacLearner::PolicyLossInputs {
  template <typename T>
  struct Named {
    T observations, noise;

    void Flatten(std::vector<T>& out) const { out.assign({observations, noise}); }
    static Named Unflatten(const std::vector<T>& in) { return {in[0], in[1]}; }
  };
};

Var SquashLogStd(const Var& raw, double log_std_min, double log_std_max) {
  const double half_range = 0.5 * (log_std_max - log_std_min);
  return autodiff::AddScalar(autodiff::MulScalar(autodiff::Tanh(raw), half_range),
                             log_std_min + half_range);
}

SquashedGaussianSample SampleSquashedGaussian(const Var& mean, const Var& log_std, const Var& noise,
                                              const std::vector<float>& scale,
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
      autodiff::AddScalar(autodiff::MulScalar(autodiff::Square(eps), -0.5), -kHalfLog2Pi) - log_std;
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

SacLearner::SacLearner(const SacConfig& config, const SacDimensions& dims, ContextMethod* method,
                       uint64_t seed)
    : config_(config),
      dims_(dims),
      method_(method != nullptr ? method : &no_method_),
      update_rng_(seed, 1),
      act_rng_(seed, 2) {
  CTXRL_CHECK(ValidateSacConfig(config).ok()) << ValidateSacConfig(config).message();
  const ConditioningSpec spec = method_->spec();
  const int o = dims.observation_dim, a = dims.action_dim, f = spec.feature_dim;
  CTXRL_CHECK(o >= 1 && a >= 1 && f >= 0)
      << "SacLearner dims obs " << o << " act " << a << " features " << f;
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
  actor_ = std::make_unique<nn::AdaptedMlp>(
      o + f, hidden, std::vector<nn::HeadSpec>{{"mean", a}, {"log_std", a}}, spec.adapter, init);
  const auto make_critic = [&] {
    return std::make_unique<nn::AdaptedMlp>(o + a + f, hidden, std::vector<nn::HeadSpec>{{"q", 1}},
                                            spec.adapter, init);
  };
  q1_ = make_critic();
  q2_ = make_critic();
  q1_target_ = make_critic();
  q2_target_ = make_critic();
  log_alpha_ = temperature_parameters_.Add(
      "log_alpha", Tensor::Full({1}, static_cast<float>(config.initial_log_alpha())));

  // what each loss trains: SAC's networks and the method's parameters of the same network
  actor_parameters_.Extend("", actor_->parameters());
  actor_parameters_.Extend("method", method_->RlParameters(SacNetwork::kActor));
  const nn::AdaptedMlp* online[2] = {q1_.get(), q2_.get()};
  const nn::AdaptedMlp* target[2] = {q1_target_.get(), q2_target_.get()};
  const SacNetwork method_online[2] = {SacNetwork::kCritic1, SacNetwork::kCritic2};
  const SacNetwork method_target[2] = {SacNetwork::kTargetCritic1, SacNetwork::kTargetCritic2};
  for (int i = 0; i < 2; ++i) {
    online_critic_[i].Extend("", online[i]->parameters());
    online_critic_[i].Extend("method", method_->RlParameters(method_online[i]));
    target_critic_[i].Extend("", target[i]->parameters());
    target_critic_[i].Extend("method", method_->RlParameters(method_target[i]));
    nn::CopyParameters(online_critic_[i], target_critic_[i]);
    const std::string name = absl::StrCat("q", i + 1);
    critic_parameters_.Extend(name, online_critic_[i]);
    target_parameters_.Extend(name, target_critic_[i]);
  }
  checkpoint_parameters_.Extend("actor", actor_parameters_);
  checkpoint_parameters_.Extend("critic", critic_parameters_);
  checkpoint_parameters_.Extend("target_critic", target_parameters_);
  checkpoint_parameters_.Extend("temperature", temperature_parameters_);
  checkpoint_parameters_.Extend("method", method_->OwnParameters());

  nn::AdamOptions options;
  options.learning_rate = config.actor_learning_rate();
  actor_optimizer_ = std::make_unique<nn::Adam>(actor_parameters_.vars(), options);
  options.learning_rate = config.critic_learning_rate();
  // one per critic, so that the two critic steps can run side by side (Adam is elementwise:
  // the same steps as one optimizer over both)
  for (int i = 0; i < 2; ++i) {
    critic_optimizers_[i] = std::make_unique<nn::Adam>(online_critic_[i].vars(), options);
  }
  options.learning_rate = config.alpha_learning_rate();
  alpha_optimizer_ = std::make_unique<nn::Adam>(std::vector<Var>{log_alpha_}, options);

  MakeLossSteps();
  // alpha loss = exp(log alpha) * c, c = -(mean log pi + target entropy) an input
  temperature_input_ = Tensor::Zeros({1});
  temperature_step_ = std::make_unique<nn::LossStep>(
      [this](const std::vector<Var>& in) {
        return std::vector<Var>{autodiff::Sum(autodiff::Exp(log_alpha_) * in[0])};
      },
      config.compiled_updates());
}

void SacLearner::MakeLossSteps() {
  const bool compiled = config_.compiled_updates();
  critic_step_.reset();
  next_action_step_.reset();
  soft_target_step_.reset();
  for (auto& step : target_q_steps_) step.reset();
  for (auto& step : one_critic_steps_) step.reset();
  if (CriticsShareAdapter()) {
    critic_step_ = std::make_unique<nn::LossStep>(
        [this](const std::vector<Var>& in) { return CriticLossGraph(in); }, compiled);
  } else {
    // TdTargetGraph in three steps, so that the two target critics can run side by side (they
    // share no adapter weights either: a method's target critics are its critics' copies)
    next_action_step_ = std::make_unique<nn::LossStep>(
        [this](const std::vector<Var>& in) {
          const auto named = NextActionInputs::Named<Var>::Unflatten(in);
          const SquashedGaussianSample next =
              NextActionGraph(named.next_observations, named.next_noise, conditioning_vars_);
          return std::vector<Var>{autodiff::Mean(next.log_prob), next.action, next.log_prob};
        },
        compiled);
    for (int i = 0; i < 2; ++i) {
      target_q_steps_[i] = std::make_unique<nn::LossStep>(
          [this, i](const std::vector<Var>& in) {
            const auto named = TargetQInputs::Named<Var>::Unflatten(in);
            autodiff::NoGradScope no_grad;
            const Var q = CriticForward(
                i == 0 ? *q1_target_ : *q2_target_, named.next_observations, named.next_actions,
                Condition(i == 0 ? SacNetwork::kTargetCritic1 : SacNetwork::kTargetCritic2,
                          conditioning_vars_, true),
                false);
            return std::vector<Var>{autodiff::Mean(q), q};
          },
          compiled);
    }
    soft_target_step_ = std::make_unique<nn::LossStep>(
        [this](const std::vector<Var>& in) {
          const auto named = SoftTargetInputs::Named<Var>::Unflatten(in);
          const Var y = SoftTdTargetGraph(named.rewards, named.discounts, named.q1, named.q2,
                                          named.next_log_prob);
          return std::vector<Var>{autodiff::Mean(y), y};
        },
        compiled);
    for (int i = 0; i < 2; ++i) {
      one_critic_steps_[i] = std::make_unique<nn::LossStep>(
          [this, i](const std::vector<Var>& in) { return OneCriticLossGraph(i, in); }, compiled);
    }
  }
  actor_step_ = std::make_unique<nn::LossStep>(
      [this](const std::vector<Var>& in) { return ActorLossGraph(in); }, compiled);
  log_prob_step_ = std::make_unique<nn::LossStep>(
      [this](const std::vector<Var>& in) { return LogProbGraph(in); }, compiled);
}

void SacLearner::SetConditioning(const std::vector<Tensor>& inputs, bool kept) {
  bool same_shapes = inputs.size() == conditioning_.size();
  bool same_buffers = same_shapes;
  for (size_t i = 0; same_shapes && i < inputs.size(); ++i) {
    same_shapes = inputs[i].shape() == conditioning_[i].shape();
    same_buffers = same_buffers && inputs[i].data() == conditioning_[i].data();
  }
  // the losses' traced graphs read conditioning_: the method's kept buffers themselves, or
  // buffers of our own refilled in place
  if (same_shapes && same_buffers && conditioning_shared_) return;
  if (same_shapes && !kept && !conditioning_shared_) {
    for (size_t i = 0; i < inputs.size(); ++i) conditioning_[i].CopyFrom(inputs[i]);
    return;
  }
  // new shapes or other buffers: losses traced anew around them
  conditioning_.clear();
  conditioning_vars_.clear();
  conditioning_shared_ = kept;
  for (const Tensor& t : inputs) {
    conditioning_.push_back(kept ? t : t.Clone());
    conditioning_vars_.push_back(Var::Constant(conditioning_.back()));
  }
  MakeLossSteps();
}

std::vector<std::pair<std::string, nn::Adam*>> SacLearner::Optimizers() const {
  std::vector<std::pair<std::string, nn::Adam*>> optimizers = {
      {"actor", actor_optimizer_.get()},
      {"critic.q1", critic_optimizers_[0].get()},
      {"critic.q2", critic_optimizers_[1].get()},
      {"temperature", alpha_optimizer_.get()}};
  for (const auto& [name, optimizer] : method_->OwnOptimizers()) {
    optimizers.emplace_back(absl::StrCat("method.", name), optimizer);
  }
  return optimizers;
}

nn::CheckpointContents SacLearner::Contents() {
  nn::CheckpointContents contents;
  contents.parameters = &checkpoint_parameters_;
  contents.optimizers = Optimizers();
  contents.streams = {{"update_noise", &update_rng_}, {"act_noise", &act_rng_}};
  for (const auto& [name, stream] : method_->OwnStreams()) {
    contents.streams.emplace_back(absl::StrCat("method.", name), stream);
  }
  contents.counters = {{"updates", &updates_}};
  return contents;
}

absl::StatusOr<std::string> SacLearner::SaveState() const {
  // serialising only reads through the pointers
  return nn::SerializeCheckpoint(const_cast<SacLearner*>(this)->Contents());
}

absl::Status SacLearner::LoadState(absl::string_view state, absl::string_view where) {
  return nn::RestoreCheckpoint(state, where, Contents());
}

absl::Status SacLearner::SaveCheckpoint(const std::string& path) const {
  return nn::SaveCheckpoint(path, const_cast<SacLearner*>(this)->Contents());
}

absl::Status SacLearner::LoadCheckpoint(const std::string& path) {
  return nn::LoadCheckpoint(path, Contents());
}

double SacLearner::alpha() const {
  return config_.autotune_alpha() ? std::exp(static_cast<double>(log_alpha_.value()[0]))
                                  : config_.fixed_alpha();
}

Conditioning SacLearner::Condition(SacNetwork network, absl::Span<const Var> inputs,
                                   bool no_grad) const {
  if (!no_grad) return method_->Condition(network, inputs);
  autodiff::NoGradScope scope;
  return method_->Condition(network, inputs);
}

SacLearner::ActorOutput SacLearner::ActorForward(const Var& observations,
                                                 const Conditioning& c) const {
  const std::vector<Var> out =
      actor_->Forward(ConcatDefined({observations, c.features}), c.adapter);
  return {out[0], SquashLogStd(out[1], config_.log_std_min(), config_.log_std_max())};
}

Var SacLearner::CriticForward(const nn::AdaptedMlp& critic, const Var& observations,
                              const Var& actions, const Conditioning& c, bool frozen) {
  return critic.Forward(ConcatDefined({observations, actions, c.features}), c.adapter, frozen)[0];
}

const nn::GeneratedWeights<float>* SacLearner::SharedAdapterWeights(const Conditioning& a,
                                                                    const Conditioning& b) {
  const auto* wa = std::get_if<nn::GeneratedWeights<float>>(&a.adapter);
  const auto* wb = std::get_if<nn::GeneratedWeights<float>>(&b.adapter);
  if (wa == nullptr || wb == nullptr || wa->tensors.size() != wb->tensors.size()) return nullptr;
  for (size_t i = 0; i < wa->tensors.size(); ++i) {
    if (wa->tensors[i].node() != wb->tensors[i].node()) return nullptr;
  }
  return wa;
}

bool SacLearner::CriticsShareAdapter() const {
  // none yet (the constructor's steps; a method that conditions on inputs gets new steps
  // with its first ones)
  if (conditioning_vars_.empty()) return false;
  return SharedAdapterWeights(Condition(SacNetwork::kCritic1, conditioning_vars_, true),
                              Condition(SacNetwork::kCritic2, conditioning_vars_, true)) !=
         nullptr;
}

std::pair<Var, Var> SacLearner::CriticPair(const nn::AdaptedMlp& a, const nn::AdaptedMlp& b,
                                           const Var& observations, const Var& actions,
                                           const Conditioning& ca, const Conditioning& cb,
                                           bool frozen) {
  // one set of adapter weights for both (DMA*-SH's shared ones): read it once for the pair
  const nn::GeneratedWeights<float>* shared = SharedAdapterWeights(ca, cb);
  if (shared == nullptr) {
    return {CriticForward(a, observations, actions, ca, frozen),
            CriticForward(b, observations, actions, cb, frozen)};
  }
  const std::vector<std::vector<Var>> q =
      nn::AdaptedMlp::ForwardSharingAdapter({&a, &b},
                                            {ConcatDefined({observations, actions, ca.features}),
                                             ConcatDefined({observations, actions, cb.features})},
                                            *shared, {frozen, frozen});
  return {q[0][0], q[1][0]};
}

Tensor SacLearner::DrawNoise(int64_t rows, Rng& rng) const {
  Tensor noise = Tensor::Empty({rows, dims_.action_dim});
  rng.FillNormal(absl::MakeSpan(noise.data(), noise.size()), 0.0f, 1.0f);
  return noise;
}

SquashedGaussianSample SacLearner::SamplePolicy(const Var& observations, const Conditioning& c,
                                                const Var& noise) const {
  const ActorOutput out = ActorForward(observations, c);
  return SampleSquashedGaussian(out.mean, out.log_std, noise, action_scale_, action_bias_);
}

Var SacLearner::AlphaVar() const {
  if (!config_.autotune_alpha()) {
    return Var::Constant(Tensor::Full({1}, static_cast<float>(config_.fixed_alpha())));
  }
  return autodiff::Exp(autodiff::Detach(log_alpha_));  // read at every replay, no gradient
}

SquashedGaussianSample SacLearner::NextActionGraph(const Var& next_observations,
                                                   const Var& next_noise,
                                                   absl::Span<const Var> conditioning) const {
  autodiff::NoGradScope no_grad;
  // the context of s' is that of s (one episode, one context)
  return SamplePolicy(next_observations, Condition(SacNetwork::kActor, conditioning, true),
                      next_noise);
}

Var SacLearner::SoftTdTargetGraph(const Var& rewards, const Var& discounts, const Var& q1,
                                  const Var& q2, const Var& next_log_prob) const {
  autodiff::NoGradScope no_grad;
  const Var q = MinimumColumns(q1, q2);
  const Var soft_value = q - next_log_prob * AlphaVar();
  // the env discount: 0 ends the target at a terminal state, 1 bootstraps a truncation
  return rewards + autodiff::MulScalar(discounts * soft_value, config_.discount());
}

Var SacLearner::TdTargetGraph(const Var& rewards, const Var& discounts,
                              const Var& next_observations, const Var& next_noise,
                              absl::Span<const Var> conditioning) const {
  autodiff::NoGradScope no_grad;
  // (Eq. 3) a' ~ pi(.|s'), soft value min_j Q'_j(s', a') - alpha log pi(a'|s')
  const SquashedGaussianSample next = NextActionGraph(next_observations, next_noise, conditioning);
  const auto [q1, q2] =
      CriticPair(*q1_target_, *q2_target_, next_observations, next.action,
                 Condition(SacNetwork::kTargetCritic1, conditioning, true),
                 Condition(SacNetwork::kTargetCritic2, conditioning, true), false);
  return SoftTdTargetGraph(rewards, discounts, q1, q2, next.log_prob);
}

std::vector<Var> SacLearner::CriticLossGraph(const std::vector<Var>& flat) const {
  const auto in = CriticLossInputs::Named<Var>::Unflatten(flat);
  const Var y = TdTargetGraph(in.rewards, in.discounts, in.next_observations, in.next_noise,
                              conditioning_vars_);
  const auto [q1, q2] =
      CriticPair(*q1_, *q2_, in.observations, in.actions,
                 Condition(SacNetwork::kCritic1, conditioning_vars_, false),
                 Condition(SacNetwork::kCritic2, conditioning_vars_, false), false);
  return {autodiff::Mse(q1, y) + autodiff::Mse(q2, y), autodiff::Mean(q1), autodiff::Mean(y)};
}

std::vector<Var> SacLearner::OneCriticLossGraph(int i, const std::vector<Var>& flat) const {
  const auto in = OneCriticLossInputs::Named<Var>::Unflatten(flat);
  const Var q = CriticForward(
      i == 0 ? *q1_ : *q2_, in.observations, in.actions,
      Condition(i == 0 ? SacNetwork::kCritic1 : SacNetwork::kCritic2, conditioning_vars_, false),
      false);
  return {autodiff::Mse(q, in.targets), autodiff::Mean(q)};
}

std::vector<Var> SacLearner::ActorLossGraph(const std::vector<Var>& flat) const {
  const auto in = PolicyLossInputs::Named<Var>::Unflatten(flat);
  const SquashedGaussianSample pi = SamplePolicy(
      in.observations, Condition(SacNetwork::kActor, conditioning_vars_, false), in.noise);
  // the critics as constants: the actor loss trains the actor (and the method's actor part)
  const auto [q1, q2] = CriticPair(*q1_, *q2_, in.observations, pi.action,
                                   Condition(SacNetwork::kCritic1, conditioning_vars_, true),
                                   Condition(SacNetwork::kCritic2, conditioning_vars_, true), true);
  const Var q = MinimumColumns(q1, q2);
  return {autodiff::Mean(pi.log_prob * AlphaVar() - q), autodiff::Mean(pi.log_prob)};
}

std::vector<Var> SacLearner::LogProbGraph(const std::vector<Var>& flat) const {
  autodiff::NoGradScope no_grad;
  const auto in = PolicyLossInputs::Named<Var>::Unflatten(flat);
  return {
      autodiff::Mean(SamplePolicy(in.observations,
                                  Condition(SacNetwork::kActor, conditioning_vars_, true), in.noise)
                         .log_prob)};
}

Tensor SacLearner::TdTarget(const TransitionBatch& batch) {
  const std::vector<Tensor> conditioning = method_->ConditioningInputs(batch, /*training=*/true);
  const Tensor noise = DrawNoise(batch.size(), update_rng_);
  autodiff::NoGradScope no_grad;
  std::vector<Var> conditioning_vars;
  for (const Tensor& t : conditioning) conditioning_vars.push_back(Var::Constant(t));
  return TdTargetGraph(Var::Constant(batch.rewards), Var::Constant(batch.discounts),
                       Var::Constant(batch.next_observations), Var::Constant(noise),
                       conditioning_vars)
      .value();
}

std::map<std::string, std::vector<std::string>> SacLearner::LossReach(
    const TransitionBatch& batch) {
  SetConditioning(method_->ConditioningInputs(batch, /*training=*/true), /*kept=*/false);
  Rng noise_rng(0, 0);  // the learner's own streams stay untouched
  const Tensor noise = DrawNoise(batch.size(), noise_rng);
  std::vector<Tensor> critic_inputs, policy_inputs;
  CriticLossInputs::Named<Tensor>{batch.observations, batch.actions,           batch.rewards,
                                  batch.discounts,    batch.next_observations, noise}
      .Flatten(critic_inputs);
  PolicyLossInputs::Named<Tensor>{batch.observations, noise}.Flatten(policy_inputs);
  const auto constants = [](const std::vector<Tensor>& tensors) {
    std::vector<Var> vars;
    for (const Tensor& t : tensors) vars.push_back(Var::Constant(t));
    return vars;
  };
  const auto reach = [&](const Var& loss) {
    checkpoint_parameters_.ZeroGrad();
    loss.Backward();
    const std::vector<std::string> names = checkpoint_parameters_.NamesWithGradient();
    checkpoint_parameters_.ZeroGrad();
    return names;
  };
  std::map<std::string, std::vector<std::string>> reached;
  reached["critic"] = reach(CriticLossGraph(constants(critic_inputs))[0]);
  reached["actor"] = reach(ActorLossGraph(constants(policy_inputs))[0]);
  temperature_input_[0] = 1.0f;
  reached["temperature"] =
      reach(autodiff::Sum(autodiff::Exp(log_alpha_) * Var::Constant(temperature_input_)));
  for (const std::string& name : method_->OwnLossReach(batch)) {
    reached["method"].push_back(absl::StrCat("method.", name));
  }
  return reached;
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

  // (0) the method's own losses (dynamics model, KL; nothing for DR), and the conditioning
  // inputs of this update's RL steps (constants: RL losses never reach what made them)
  CTXRL_ASSIGN_OR_RETURN(const MethodUpdate method, method_->Update(batch));
  metrics.context_loss = method.loss;
  CTXRL_RETURN_IF_ERROR(CheckFinite("context", metrics.context_loss, updates_));
  SetConditioning(method.conditioning_inputs, method.conditioning_kept);

  // (1)-(4) the RL steps; the method's backward half and optimizer steps meanwhile on the
  // second GEMM thread, if there is one (they share no state: docs/architecture.md, "Two
  // cores on one update"), else after them
  absl::Status status;
  if (!method.step_pending) {
    status = RlSteps(batch, metrics);
  } else {
    tensor::ParallelOnGemmThreads([&](int part, int parts) {
      if (part == 0) status = RlSteps(batch, metrics);
      if (part == parts - 1) method_->ApplyUpdate();
    });
  }
  CTXRL_RETURN_IF_ERROR(status);
  metrics.alpha = alpha();
  ++updates_;
  return metrics;
}

absl::Status SacLearner::RlSteps(const TransitionBatch& batch, SacMetrics& metrics) {
  const int64_t b = batch.size();
  // the losses' inputs live in persistent buffers (a compiled update allocates nothing)
  if (!next_noise_.defined() || next_noise_.dim(0) != b) {
    next_noise_ = Tensor::Empty({b, dims_.action_dim});
    policy_noise_ = Tensor::Empty({b, dims_.action_dim});
  }
  auto fill_noise = [&](const Tensor& noise) {
    update_rng_.FillNormal(absl::MakeSpan(noise.data(), noise.size()), 0.0f, 1.0f);
  };

  // (1) + (2) critic step on both critics, towards the soft TD target of a' ~ pi(s')
  fill_noise(next_noise_);
  if (critic_step_ != nullptr) {
    CriticLossInputs::Named<Tensor>{batch.observations, batch.actions,           batch.rewards,
                                    batch.discounts,    batch.next_observations, next_noise_}
        .Flatten(critic_inputs_);
    const absl::Span<const double> critic = critic_step_->Evaluate(critic_inputs_);
    metrics.critic_loss = critic[0];
    CTXRL_RETURN_IF_ERROR(CheckFinite("critic", metrics.critic_loss, updates_));
    metrics.q1 = critic[1];
    metrics.target = critic[2];
    nn::Adam* const both[] = {critic_optimizers_[0].get(), critic_optimizers_[1].get()};
    critic_step_->Apply(both);
  } else {
    CTXRL_RETURN_IF_ERROR(CriticStepsSideBySide(batch, metrics));
  }

  // (3) delayed policy update, compensated by policy_frequency actor steps (CleanRL)
  if (updates_ % config_.policy_frequency() == 0) {
    metrics.actor_updated = true;
    PolicyLossInputs::Named<Tensor>{batch.observations, policy_noise_}.Flatten(policy_inputs_);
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

  // (4) Polyak averaging of the target critics (the method's critic parameters included)
  if (updates_ % config_.target_network_frequency() == 0) {
    for (int i = 0; i < 2; ++i)
      nn::PolyakUpdate(online_critic_[i], target_critic_[i], config_.tau());
  }
  return absl::OkStatus();
}

absl::Status SacLearner::CriticStepsSideBySide(const TransitionBatch& batch,
                                               SacMetrics& metrics) {
  // y once, without a gradient: a' ~ pi(s'), then the two target critics on their own GEMM
  // threads (in turn on one), then y from both; then each critic's loss, backward and Adam
  // step on its own thread. Each step computes what TdTargetGraph and the two-critic loss
  // compute for it.
  NextActionInputs::Named<Tensor>{batch.next_observations, next_noise_}.Flatten(
      next_action_inputs_);
  next_action_step_->Evaluate(next_action_inputs_);
  TargetQInputs::Named<Tensor>{batch.next_observations, next_action_step_->output(1)}.Flatten(
      target_q_inputs_);
  tensor::ParallelOnGemmThreads([&](int part, int parts) {
    for (int i = part; i < 2; i += parts) target_q_steps_[i]->Evaluate(target_q_inputs_);
  });
  SoftTargetInputs::Named<Tensor>{batch.rewards, batch.discounts, target_q_steps_[0]->output(1),
                                  target_q_steps_[1]->output(1), next_action_step_->output(2)}
      .Flatten(soft_target_inputs_);
  metrics.target = soft_target_step_->Evaluate(soft_target_inputs_)[0];
  OneCriticLossInputs::Named<Tensor>{batch.observations, batch.actions,
                                     soft_target_step_->output(1)}
      .Flatten(one_critic_inputs_);
  double loss[2], mean_q[2];
  tensor::ParallelOnGemmThreads([&](int part, int parts) {
    for (int i = part; i < 2; i += parts) {
      const absl::Span<const double> values = one_critic_steps_[i]->Evaluate(one_critic_inputs_);
      loss[i] = values[0];
      mean_q[i] = values[1];
    }
  });
  // the sum in float, as the two-critic loss adds them
  metrics.critic_loss = static_cast<float>(loss[0]) + static_cast<float>(loss[1]);
  metrics.critic1_loss = loss[0];
  metrics.critic2_loss = loss[1];
  CTXRL_RETURN_IF_ERROR(CheckFinite("critic", metrics.critic_loss, updates_));
  metrics.q1 = mean_q[0];
  tensor::ParallelOnGemmThreads([&](int part, int parts) {
    for (int i = part; i < 2; i += parts) one_critic_steps_[i]->Apply(*critic_optimizers_[i]);
  });
  return absl::OkStatus();
}

Tensor SacLearner::Act(const TransitionBatch& inputs, bool deterministic) {
  CTXRL_CHECK(inputs.observations.rank() == 2 &&
              inputs.observations.dim(1) == dims_.observation_dim)
      << "SacLearner::Act observations " << inputs.observations.ShapeString();
  // acting while collecting uses the method's training-time behaviour (docs/protocol.md)
  const std::vector<Tensor> conditioning =
      method_->ConditioningInputs(inputs, /*training=*/!deterministic);
  autodiff::NoGradScope no_grad;
  std::vector<Var> conditioning_vars;
  for (const Tensor& t : conditioning) conditioning_vars.push_back(Var::Constant(t));
  const Conditioning c = method_->Condition(SacNetwork::kActor, conditioning_vars);
  const Var observations = Var::Constant(inputs.observations);
  if (!deterministic) {
    const Var noise = Var::Constant(DrawNoise(inputs.observations.dim(0), act_rng_));
    return SamplePolicy(observations, c, noise).action.value();
  }
  const ActorOutput out = ActorForward(observations, c);
  Tensor action = autodiff::Tanh(out.mean).value().Clone();
  const int64_t a = dims_.action_dim;
  for (int64_t i = 0; i < action.size(); ++i) {
    action[i] = action[i] * action_scale_[i % a] + action_bias_[i % a];
  }
  return action;
}

}  // namespace ctxrl::rl
