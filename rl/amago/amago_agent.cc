#include "rl/amago/amago_agent.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "base/status_macros.h"
#include "nn/checkpoint.h"
#include "nn/grad_clip.h"
#include "nn/polyak.h"
#include "rl/amago/amago_config.h"
#include "rl/amago/td_target.h"
#include "rl/check_finite.h"

namespace ctxrl::rl::amago {
namespace {

using autodiff::Var;
using tensor::Tensor;

// A [G, 1] column of per-discount values.
Tensor Column(int g, const std::function<double(int)>& value) {
  Tensor t = Tensor::Empty({g, 1});
  for (int i = 0; i < g; ++i) t[i] = static_cast<float>(value(i));
  return t;
}

void FillNormal(Rng& rng, const Tensor& t) {
  rng.FillNormal(absl::MakeSpan(t.data(), t.size()), 0.0f, 1.0f);
}

}  // namespace

absl::StatusOr<std::unique_ptr<AmagoAgent>> AmagoAgent::Create(
    const AmagoConfig& config, const AgentEnvironment& environment) {
  CTXRL_RETURN_IF_ERROR(ValidateAmagoConfig(config));
  if (environment.observation_dim < 1 || environment.action_dim < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("Amago on env '", environment.env, "': observation_dim ",
                     environment.observation_dim, ", action_dim ", environment.action_dim,
                     "; expected >= 1"));
  }
  const size_t a = static_cast<size_t>(environment.action_dim);
  if (environment.action_minimum.size() != a || environment.action_maximum.size() != a) {
    return absl::InvalidArgumentError(absl::StrCat(
        "Amago on env '", environment.env, "': action bounds of sizes ",
        environment.action_minimum.size(), " and ", environment.action_maximum.size(),
        " for action_dim ", a));
  }
  for (size_t j = 0; j < a; ++j) {
    if (!(environment.action_minimum[j] < environment.action_maximum[j]) ||
        !std::isfinite(environment.action_minimum[j]) ||
        !std::isfinite(environment.action_maximum[j])) {
      return absl::InvalidArgumentError(absl::StrCat(
          "Amago on env '", environment.env, "': action bound ", j, " is [",
          environment.action_minimum[j], ", ", environment.action_maximum[j],
          "]; expected finite with minimum < maximum"));
    }
  }
  return std::make_unique<AmagoAgent>(config, environment);
}

AmagoAgent::AmagoAgent(const AmagoConfig& config, const AgentEnvironment& environment)
    : config_(config),
      window_(AmagoWindow(config, environment.env)),
      observation_dim_(environment.observation_dim),
      action_dim_(environment.action_dim),
      gammas_(Gammas(config)),
      scaling_(ActionScaling::FromBounds(environment.action_minimum, environment.action_maximum)),
      update_rng_(environment.seed, 1),
      subset_rng_(environment.seed, 2),
      act_rng_(environment.seed, 3) {
  const int g = num_gammas();
  const int64_t input_dim = StepInputDim(observation_dim_, action_dim_);
  const bool two_hot = config.critic_kind() == CRITIC_KIND_TWO_HOT;
  const int64_t outputs = two_hot ? config.num_bins() : 1;
  Rng init(environment.seed, 0);
  input_norm_ = std::make_unique<InputNorm>(input_dim, config.input_norm_beta());
  backbone_ = std::make_unique<Backbone>(config, input_dim, init);
  actor_ = std::make_unique<Actor>(config, config.state_dim(), action_dim_, g, init);
  critics_ =
      std::make_unique<CriticEnsemble>(config, config.state_dim(), action_dim_, outputs, init);
  // targets start as copies (AMAGO's hard_sync_targets); their own draws are overwritten
  Rng unused(environment.seed, 5);
  target_actor_ = std::make_unique<Actor>(config, config.state_dim(), action_dim_, g, unused);
  target_critics_ =
      std::make_unique<CriticEnsemble>(config, config.state_dim(), action_dim_, outputs, unused);
  nn::CopyParameters(actor_->parameters(), target_actor_->parameters());
  nn::CopyParameters(critics_->parameters(), target_critics_->parameters());
  popart_ = std::make_unique<PopArt>(g, config.popart_beta(), config.popart_init_nu());
  exploration_ = std::make_unique<EpsilonGreedy>(config, Rng(environment.seed, 4));

  networks_.backbone = backbone_.get();
  networks_.actor = actor_.get();
  networks_.target_actor = target_actor_.get();
  networks_.critics = critics_.get();
  networks_.target_critics = target_critics_.get();
  networks_.gamma_features = GammaFeatures(gammas_);
  if (two_hot) {
    bins_ = std::make_unique<TwoHotBins>(config.num_bins(), config.min_return(),
                                         config.max_return());
    networks_.bin_centres = Tensor::Empty({config.num_bins()});
    for (int i = 0; i < config.num_bins(); ++i) {
      networks_.bin_centres[i] = static_cast<float>(bins_->centres()[static_cast<size_t>(i)]);
    }
  }

  trainable_.Extend("backbone", backbone_->parameters());
  trainable_.Extend("actor", actor_->parameters());
  trainable_.Extend("critics", critics_->parameters());
  trainable_vars_ = trainable_.vars();
  checkpoint_.Extend("backbone", backbone_->parameters());
  checkpoint_.Extend("actor", actor_->parameters());
  checkpoint_.Extend("critics", critics_->parameters());
  checkpoint_.Extend("target_actor", target_actor_->parameters());
  checkpoint_.Extend("target_critics", target_critics_->parameters());
  checkpoint_.Extend("input_norm", input_norm_->state());
  checkpoint_.Extend("popart", popart_->state());

  nn::AdamOptions adam;
  adam.learning_rate = LearningRate(0);
  adam.weight_decay = config.weight_decay();
  optimizer_ = std::make_unique<nn::Adam>(trainable_vars_, adam);

  const AmagoNetworks* networks = &networks_;
  const AmagoConfig* cfg = &config_;
  value_step_ = std::make_unique<ValueStep>(
      [networks, cfg](const ValueInputs<Var>& in) { return ValueGraph(*networks, *cfg, in); },
      config.compiled());
  loss_step_ = std::make_unique<LossStep>(
      [networks, cfg](const LossInputs<Var>& in) { return LossGraph(*networks, *cfg, in); },
      config.compiled());
  acting_step_ = std::make_unique<ActingStep>(
      [networks](const ActingInputs<Var>& in) { return ActingGraph(*networks, in); },
      config.compiled());
}

double AmagoAgent::LearningRate(int64_t update) const {
  // AMAGO's LambdaLR: min((t + 1) / warmup, 1)
  const int warmup = config_.lr_warmup_steps();
  const double factor =
      warmup == 0 ? 1.0 : std::min(static_cast<double>(update + 1) / warmup, 1.0);
  return config_.learning_rate() * factor;
}

absl::Status AmagoAgent::Update(const TransitionBatch& batch) {
  absl::StatusOr<AmagoMetrics> metrics = UpdateWithMetrics(batch);
  if (!metrics.ok()) return metrics.status();
  last_metrics_ = *metrics;
  return absl::OkStatus();
}

std::vector<Diagnostic> AmagoAgent::LastDiagnostics() const {
  if (!last_metrics_.has_value()) return {};
  const AmagoMetrics& m = *last_metrics_;
  return {{"loss", m.loss},
          {"actor_loss", m.actor_loss},
          {"critic_loss", m.critic_loss},
          {"dpg_loss", m.dpg_loss},
          {"target", m.target},
          {"approved", m.approved},
          {"gradient_norm", m.gradient_norm},
          {"learning_rate", m.learning_rate}};
}

absl::StatusOr<AmagoMetrics> AmagoAgent::UpdateWithMetrics(const TransitionBatch& batch) {
  CTXRL_CHECK(batch.window_observations.defined() && batch.window_observations.dim(1) == window_)
      << "AmagoAgent::Update needs windows of " << window_ << " tokens, got "
      << (batch.window_observations.defined() ? batch.window_observations.ShapeString()
                                              : "none");
  AmagoMetrics metrics;
  metrics.update = updates_;
  const ReplaySequences seq = MakeReplaySequences(batch, scaling_);
  const int64_t r = seq.valid.size(), a = action_dim_;
  const int g = num_gammas(), c = config_.num_critics();
  const int64_t kv = config_.num_actions_for_value(), kt = config_.num_actions_for_target();

  // (1) statistics of this batch first, then the no-grad values of the forward pass
  input_norm_->Update(seq.inputs, &seq.step_valid);
  const Tensor x = input_norm_->Normalize(seq.inputs);
  const Tensor actions = seq.actions.Reshape({r, 1, a});
  const Tensor value_noise = Tensor::Empty({r, kv, g, a});
  const Tensor target_noise = Tensor::Empty({r, kt, g, a});
  FillNormal(update_rng_, value_noise);
  FillNormal(update_rng_, target_noise);
  const ValueOutputs<Tensor>& values =
      value_step_->Run({x, seq.keep, actions, value_noise, target_noise});
  const Tensor q_buffer = values.q_buffer.Clone();
  const Tensor value = values.value.Clone();
  Tensor q_next = values.q_next.Clone();

  // (2) TD targets over a drawn subset of the ensemble, in raw units
  const bool two_hot = config_.critic_kind() == CRITIC_KIND_TWO_HOT;
  if (!two_hot) {
    for (int64_t i = 0; i < q_next.size(); ++i) {
      q_next[i] = static_cast<float>(popart_->Unnormalized(q_next[i], static_cast<int>(i % g)));
    }
  }
  const int drawn = config_.num_critics_td();
  const Tensor y = EnsembleTdTargets(q_next, seq.rewards, seq.discounts, gammas_,
                                     config_.reward_multiplier(),
                                     DrawSubsets(r, g, drawn, c, subset_rng_), drawn,
                                     config_.subset_reduction());
  popart_->Update(y, &seq.valid);
  Tensor critic_targets;
  if (two_hot) {
    const int bins = config_.num_bins();
    critic_targets = Tensor::Empty({r, g, bins});
    for (int64_t i = 0; i < r * g; ++i) bins_->Encode(y[i], critic_targets.data() + i * bins);
  } else {
    critic_targets = Tensor::Empty({r, g, 1});
    for (int64_t i = 0; i < r * g; ++i) {
      critic_targets[i] =
          static_cast<float>(popart_->NormalizeValue(y[i], static_cast<int>(i % g)));
    }
  }
  // the filter on A = mean_c Q(s, a) - V(s), and the masked means as weights
  double valid = 0.0;
  for (int64_t i = 0; i < r; ++i) valid += seq.valid[i];
  metrics.valid_transitions = static_cast<int64_t>(valid);
  const Tensor actor_weights = Tensor::Empty({r, g, 1});
  const Tensor critic_weights = Tensor::Empty({r, g});
  const Tensor dpg_weights = Tensor::Empty({r, g, 1});
  double approved = 0.0, target = 0.0;
  for (int64_t i = 0; i < r; ++i) {
    for (int j = 0; j < g; ++j) {
      double q = 0.0;
      for (int m = 0; m < c; ++m) q += q_buffer[(m * r + i) * g + j];
      const double advantage = q / c - value[i * g + j];
      const double filter = config_.filter() == FILTER_KIND_BINARY
                                ? (advantage > 0 ? 1.0 : 0.0)
                                : std::max(std::exp(advantage), 1e-7);
      const double m = seq.valid[i];
      actor_weights[i * g + j] =
          static_cast<float>(config_.offline_coeff() * filter * m / (valid * g));
      critic_weights[i * g + j] = static_cast<float>(m / (valid * c * g));
      dpg_weights[i * g + j] = static_cast<float>(config_.online_coeff() * m / (valid * g));
      approved += m * (advantage > 0 ? 1.0 : 0.0) / (valid * g);
      if (j == g - 1) target += m * y[i * g + j] / valid;
    }
  }
  metrics.approved = approved;
  metrics.target = target;

  // (3) one step of actor + critic_loss_weight * critic through the shared backbone
  const BufferActionTerms terms = MakeBufferActionTerms(seq.actions);
  LossInputs<Tensor> loss_inputs;
  loss_inputs.inputs = x;
  loss_inputs.keep = seq.keep;
  loss_inputs.actions = actions;
  loss_inputs.pre_tanh = terms.pre_tanh;
  loss_inputs.log_jacobian = terms.log_jacobian;
  loss_inputs.actor_weights = actor_weights;
  loss_inputs.critic_targets = critic_targets;
  loss_inputs.critic_weights = critic_weights;
  loss_inputs.popart_w = popart_->w_column();
  loss_inputs.popart_b = popart_->b_column();
  loss_inputs.popart_mu = Column(g, [&](int i) { return popart_->mu(i); });
  loss_inputs.popart_sigma = Column(g, [&](int i) { return popart_->sigma(i); });
  loss_inputs.dpg_noise = value_noise;
  loss_inputs.dpg_weights = dpg_weights;
  const LossOutputs<Tensor>& losses = loss_step_->Run(loss_inputs);
  metrics.loss = losses.total[0];
  metrics.actor_loss = losses.actor[0];
  metrics.critic_loss = losses.critic[0];
  if (config_.online_coeff() > 0) metrics.dpg_loss = losses.dpg[0];
  CTXRL_RETURN_IF_ERROR(CheckFinite("Amago loss", metrics.loss, updates_));
  loss_step_->Backward(trainable_vars_);
  metrics.gradient_norm = nn::ClipGradientNorm(trainable_vars_, config_.grad_clip());
  CTXRL_RETURN_IF_ERROR(CheckFinite("Amago gradient norm", metrics.gradient_norm, updates_));
  // targets follow the pre-step weights (AMAGO averages after clipping, before the step)
  nn::PolyakUpdate(actor_->parameters(), target_actor_->parameters(), config_.tau());
  nn::PolyakUpdate(critics_->parameters(), target_critics_->parameters(), config_.tau());
  metrics.learning_rate = LearningRate(updates_);
  optimizer_->set_learning_rate(metrics.learning_rate);
  optimizer_->Step();
  ++updates_;
  return metrics;
}

Tensor AmagoAgent::Act(const TransitionBatch& inputs, bool deterministic) {
  CTXRL_CHECK(inputs.observations.rank() == 2 && inputs.observations.dim(1) == observation_dim_)
      << "AmagoAgent::Act observations " << inputs.observations.ShapeString();
  const ActingSequences seq = MakeActingSequences(inputs, scaling_);
  const Tensor x = input_norm_->Normalize(seq.inputs);
  const ActingOutputs<Tensor>& heads = acting_step_->Run({x, seq.keep});
  const int64_t n = inputs.observations.dim(0), a = action_dim_;
  Tensor actions = Tensor::Empty({n, a});
  for (int64_t i = 0; i < n * a; ++i) {
    const double u = deterministic
                         ? heads.mean[i]
                         : heads.mean[i] + std::exp(heads.log_std[i]) * act_rng_.Normal();
    actions[i] = static_cast<float>(std::tanh(u));
  }
  if (!deterministic) exploration_->Apply(seq.starts, actions);
  for (int64_t i = 0; i < n * a; ++i) {
    const int j = static_cast<int>(i % a);
    actions[i] = actions[i] * scaling_.scale[static_cast<size_t>(j)] +
                 scaling_.bias[static_cast<size_t>(j)];
  }
  return actions;
}

nn::CheckpointContents AmagoAgent::Contents() {
  nn::CheckpointContents contents;
  contents.parameters = &checkpoint_;
  contents.optimizers = {{"adamw", optimizer_.get()}};
  contents.streams = {{"update_noise", &update_rng_},
                      {"subsets", &subset_rng_},
                      {"act_noise", &act_rng_},
                      {"exploration", exploration_->mutable_rng()}};
  contents.counters = {{"updates", &updates_}, {"exploration.step", exploration_->mutable_step()}};
  contents.values = {{"exploration.multipliers", exploration_->mutable_multipliers()}};
  return contents;
}

absl::StatusOr<std::string> AmagoAgent::SaveState() const {
  return nn::SerializeCheckpoint(const_cast<AmagoAgent*>(this)->Contents());
}

absl::Status AmagoAgent::LoadState(absl::string_view state, absl::string_view where) {
  return nn::RestoreCheckpoint(state, where, Contents());
}

AgentFactory AmagoAgentFactory(const AmagoConfig& config, std::string name) {
  return [config, name](const AgentEnvironment& environment)
             -> absl::StatusOr<std::unique_ptr<Agent>> {
    CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<AmagoAgent> agent,
                           AmagoAgent::Create(config, environment));
    agent->set_name(name);
    return std::unique_ptr<Agent>(std::move(agent));
  };
}

}  // namespace ctxrl::rl::amago
