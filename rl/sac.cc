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
#include "nn/named_step.h"
#include "nn/polyak.h"
#include "nn/term_steps.h"
#include "rl/check_finite.h"
#include "rl/sac_config.h"
#include "tensor/gemm.h"

namespace ctxrl::rl {
namespace {

using autodiff::Var;
using tensor::Tensor;

}  // namespace

SacLearner::SacLearner(const SacConfig& config, const SacDimensions& dims, ContextMethod* method,
                       uint64_t seed, bool compiled_updates)
    : config_(config),
      compiled_updates_(compiled_updates),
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
  temperature_input_ = Tensor::Zeros({1});
  temperature_step_ = std::make_unique<nn::NamedStep<TemperatureInputs, TemperatureOutputs>>(
      [this](const TemperatureInputs<Var>& in) { return TemperatureLoss(log_alpha_, in); },
      compiled_updates_);
}

SacModel SacLearner::Model(const std::vector<Var>* conditioning) const {
  SacModel model;
  model.actor = actor_.get();
  model.critics[0] = q1_.get();
  model.critics[1] = q2_.get();
  model.target_critics[0] = q1_target_.get();
  model.target_critics[1] = q2_target_.get();
  model.method = method_;
  model.conditioning = conditioning != nullptr ? conditioning : &conditioning_vars_;
  model.action_scale = &action_scale_;
  model.action_bias = &action_bias_;
  model.log_std_min = config_.log_std_min();
  model.log_std_max = config_.log_std_max();
  model.discount = config_.discount();
  model.log_alpha = log_alpha_;
  model.autotune_alpha = config_.autotune_alpha();
  model.fixed_alpha = config_.fixed_alpha();
  return model;
}

void SacLearner::MakeLossSteps() {
  const bool compiled = compiled_updates_;
  const SacModel model = Model();
  next_action_step_ = std::make_unique<nn::NamedStep<NextActionInputs, NextActionOutputs>>(
      [this](const NextActionInputs<Var>& in) { return NextAction(Model(), in); }, compiled);
  target_q_steps_ = std::make_unique<nn::TermSteps<TargetQInputs, TargetQOutputs>>(
      nn::TermStructure{2, CriticsShareAdapter(model, /*target=*/true)},
      [this](int i, const TargetQInputs<Var>& in) { return TargetQ(Model(), i, in); },
      [this](const TargetQInputs<Var>& in) { return TargetQs(Model(), in); }, compiled);
  soft_target_step_ = std::make_unique<nn::NamedStep<SoftTdTargetInputs, SoftTdTargetOutputs>>(
      [this](const SoftTdTargetInputs<Var>& in) { return SoftTdTarget(Model(), in); }, compiled);
  critic_steps_ = std::make_unique<nn::TermSteps<CriticTermInputs, CriticTermOutputs>>(
      nn::TermStructure{2, CriticsShareAdapter(model, /*target=*/false)},
      [this](int i, const CriticTermInputs<Var>& in) { return CriticTerm(Model(), i, in); },
      [this](const CriticTermInputs<Var>& in) { return CriticTerms(Model(), in); }, compiled);
  actor_step_ = std::make_unique<nn::NamedStep<PolicyInputs, ActorOutputs>>(
      [this](const PolicyInputs<Var>& in) { return ActorLoss(Model(), in); }, compiled);
  log_prob_step_ = std::make_unique<nn::NamedStep<PolicyInputs, LogProbOutputs>>(
      [this](const PolicyInputs<Var>& in) { return MeanLogProb(Model(), in); }, compiled);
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

Tensor SacLearner::DrawNoise(int64_t rows, Rng& rng) const {
  Tensor noise = Tensor::Empty({rows, dims_.action_dim});
  rng.FillNormal(absl::MakeSpan(noise.data(), noise.size()), 0.0f, 1.0f);
  return noise;
}

Tensor SacLearner::TdTarget(const TransitionBatch& batch) {
  const std::vector<Tensor> conditioning = method_->ConditioningInputs(batch, /*training=*/true);
  const Tensor noise = DrawNoise(batch.size(), update_rng_);
  autodiff::NoGradScope no_grad;
  const std::vector<Var> conditioning_vars = autodiff::Constants(conditioning);
  CriticInputs<Var> in;
  in.rewards = Var::Constant(batch.rewards);
  in.discounts = Var::Constant(batch.discounts);
  in.next_observations = Var::Constant(batch.next_observations);
  in.next_noise = Var::Constant(noise);
  return rl::TdTarget(Model(&conditioning_vars), in).value();
}

std::map<std::string, std::vector<std::string>> SacLearner::LossReach(
    const TransitionBatch& batch) {
  SetConditioning(method_->ConditioningInputs(batch, /*training=*/true), /*kept=*/false);
  Rng noise_rng(0, 0);  // the learner's own streams stay untouched
  const Var noise = Var::Constant(DrawNoise(batch.size(), noise_rng));
  const Var observations = Var::Constant(batch.observations);
  const auto reach = [&](const Var& loss) {
    checkpoint_parameters_.ZeroGrad();
    loss.Backward();
    const std::vector<std::string> names = checkpoint_parameters_.NamesWithGradient();
    checkpoint_parameters_.ZeroGrad();
    return names;
  };
  std::map<std::string, std::vector<std::string>> reached;
  reached["critic"] =
      reach(CriticLoss(Model(), {observations, Var::Constant(batch.actions),
                                 Var::Constant(batch.rewards), Var::Constant(batch.discounts),
                                 Var::Constant(batch.next_observations), noise})
                .loss);
  reached["actor"] = reach(ActorLoss(Model(), {observations, noise}).loss);
  temperature_input_[0] = 1.0f;
  reached["temperature"] =
      reach(TemperatureLoss(log_alpha_, {Var::Constant(temperature_input_)}).loss);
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
  CTXRL_RETURN_IF_ERROR(CheckFinite("context loss", metrics.context_loss, updates_));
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

  // (1) the soft TD target y = r + gamma d (min_j Q'_j(s', a') - alpha log pi(a'|s')),
  // a' ~ pi(s'), without a gradient; the two target critics side by side (or, where they share
  // adapter weights, in one graph: nn/term_steps.h)
  fill_noise(next_noise_);
  const NextActionOutputs<Tensor>& next =
      next_action_step_->Run({batch.next_observations, next_noise_});
  const std::vector<TargetQOutputs<Tensor>>& q_next =
      target_q_steps_->Run({batch.next_observations, next.next_actions});
  const SoftTdTargetOutputs<Tensor>& y = soft_target_step_->Run(
      {batch.rewards, batch.discounts, q_next[0].q, q_next[1].q, next.next_log_prob});
  metrics.target = y.mean_target[0];

  // (2) a step of each critic towards y: MSE(Q_j(s, a), y), side by side as above
  const std::vector<CriticTermOutputs<Tensor>>& critics =
      critic_steps_->Run({batch.observations, batch.actions, y.target});
  metrics.critic1_loss = critics[0].loss[0];
  metrics.critic2_loss = critics[1].loss[0];
  // the sum in float, as CriticLoss adds them
  metrics.critic_loss =
      static_cast<float>(metrics.critic1_loss) + static_cast<float>(metrics.critic2_loss);
  CTXRL_RETURN_IF_ERROR(CheckFinite("critic loss", metrics.critic_loss, updates_));
  metrics.q1 = critics[0].mean_q[0];
  nn::Adam* const critic_optimizers[] = {critic_optimizers_[0].get(),
                                         critic_optimizers_[1].get()};
  critic_steps_->Apply(critic_optimizers);

  // (3) delayed policy update, compensated by policy_frequency actor steps (CleanRL)
  if (updates_ % config_.policy_frequency() == 0) {
    metrics.actor_updated = true;
    const PolicyInputs<Tensor> policy_inputs{batch.observations, policy_noise_};
    for (int i = 0; i < config_.policy_frequency(); ++i) {
      fill_noise(policy_noise_);
      const ActorOutputs<Tensor>& actor = actor_step_->Run(policy_inputs);
      metrics.actor_loss = actor.loss[0];
      CTXRL_RETURN_IF_ERROR(CheckFinite("actor loss", metrics.actor_loss, updates_));
      metrics.entropy = -actor.mean_log_prob[0];
      actor_step_->Apply(*actor_optimizer_);

      if (config_.autotune_alpha()) {
        // temperature step on a fresh no-grad sample
        fill_noise(policy_noise_);
        const double mean_log_prob = log_prob_step_->Run(policy_inputs).mean_log_prob[0];
        temperature_input_[0] = static_cast<float>(-(mean_log_prob + target_entropy_));
        metrics.alpha_loss = temperature_step_->Run({temperature_input_}).loss[0];
        CTXRL_RETURN_IF_ERROR(CheckFinite("temperature loss", metrics.alpha_loss, updates_));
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

Tensor SacLearner::Act(const TransitionBatch& inputs, bool deterministic) {
  CTXRL_CHECK(inputs.observations.rank() == 2 &&
              inputs.observations.dim(1) == dims_.observation_dim)
      << "SacLearner::Act observations " << inputs.observations.ShapeString();
  // acting while collecting uses the method's training-time behaviour (docs/protocol.md)
  const std::vector<Tensor> conditioning =
      method_->ConditioningInputs(inputs, /*training=*/!deterministic);
  autodiff::NoGradScope no_grad;
  const std::vector<Var> conditioning_vars = autodiff::Constants(conditioning);
  const SacModel model = Model(&conditioning_vars);
  const Var observations = Var::Constant(inputs.observations);
  if (!deterministic) {
    const Var noise = Var::Constant(DrawNoise(inputs.observations.dim(0), act_rng_));
    return SamplePolicy(model, observations, noise, /*no_grad=*/true).action.value();
  }
  Tensor action = autodiff::Tanh(PolicyMean(model, observations)).value().Clone();
  const int64_t a = dims_.action_dim;
  for (int64_t i = 0; i < action.size(); ++i) {
    action[i] = action[i] * action_scale_[i % a] + action_bias_[i % a];
  }
  return action;
}

}  // namespace ctxrl::rl
