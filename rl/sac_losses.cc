#include "rl/sac_losses.h"

#include <variant>

#include "autodiff/ops/ops.h"
#include "base/check.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {
namespace {

using autodiff::Var;

constexpr SacNetwork kCritic[2] = {SacNetwork::kCritic1, SacNetwork::kCritic2};
constexpr SacNetwork kTargetCritic[2] = {SacNetwork::kTargetCritic1, SacNetwork::kTargetCritic2};

// The method's conditioning of `network`; with `no_grad`, as constants (the critics inside the
// actor loss, everything inside the TD target).
Conditioning Condition(const SacModel& m, SacNetwork network, bool no_grad) {
  CTXRL_CHECK(m.method != nullptr && m.conditioning != nullptr) << "SacModel without a method";
  if (!no_grad) return m.method->Condition(network, *m.conditioning);
  autodiff::NoGradScope scope;
  return m.method->Condition(network, *m.conditioning);
}

// The parts that are defined, side by side along axis 1 (features are absent for DR).
Var ConcatDefined(std::vector<Var> parts) {
  std::vector<Var> defined;
  for (Var& part : parts) {
    if (part.defined()) defined.push_back(std::move(part));
  }
  return defined.size() == 1 ? defined.front() : autodiff::Concat(defined, 1);
}

// Q(s, a) of one critic, [B, 1]; `frozen` reads its weights as constants.
Var CriticForward(const nn::AdaptedMlp& critic, const Var& observations, const Var& actions,
                  const Conditioning& c, bool frozen) {
  return critic.Forward(ConcatDefined({observations, actions, c.features}), c.adapter, frozen)[0];
}

// The adapter weights both conditionings hold, if they hold the same ones, else null.
const nn::GeneratedWeights<float>* SharedAdapterWeights(const Conditioning& a,
                                                        const Conditioning& b) {
  const auto* wa = std::get_if<nn::GeneratedWeights<float>>(&a.adapter);
  const auto* wb = std::get_if<nn::GeneratedWeights<float>>(&b.adapter);
  if (wa == nullptr || wb == nullptr || wa->tensors.size() != wb->tensors.size()) return nullptr;
  for (size_t i = 0; i < wa->tensors.size(); ++i) {
    if (wa->tensors[i].node() != wb->tensors[i].node()) return nullptr;
  }
  return wa;
}

// {Q_a(s, a), Q_b(s, a)}: each on its own, or, when both conditionings hold the same adapter
// weights, through one adapter application (the weights read once for the pair).
std::pair<Var, Var> CriticPair(const nn::AdaptedMlp& a, const nn::AdaptedMlp& b,
                               const Var& observations, const Var& actions,
                               const Conditioning& ca, const Conditioning& cb, bool frozen) {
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

// Q1, Q2 (online, or the targets) at (s, a).
std::pair<Var, Var> BothCritics(const SacModel& m, bool target, const Var& observations,
                                const Var& actions, bool no_grad, bool frozen) {
  const nn::AdaptedMlp* const* critics = target ? m.target_critics : m.critics;
  const SacNetwork* networks = target ? kTargetCritic : kCritic;
  return CriticPair(*critics[0], *critics[1], observations, actions,
                    Condition(m, networks[0], no_grad), Condition(m, networks[1], no_grad),
                    frozen);
}

// exp(log alpha) without a gradient (or the fixed alpha), [1]; read at every replay.
Var Alpha(const SacModel& m) {
  if (!m.autotune_alpha) {
    return Var::Constant(tensor::Tensor::Full({1}, static_cast<float>(m.fixed_alpha)));
  }
  return autodiff::Exp(autodiff::Detach(m.log_alpha));
}

}  // namespace

SquashedGaussianSample SamplePolicy(const SacModel& m, const Var& observations, const Var& noise,
                                    bool no_grad) {
  const Conditioning c = Condition(m, SacNetwork::kActor, no_grad);
  const std::vector<Var> out =
      m.actor->Forward(ConcatDefined({observations, c.features}), c.adapter);
  const Var log_std = SquashLogStd(out[1], m.log_std_min, m.log_std_max);
  return SampleSquashedGaussian(out[0], log_std, noise, *m.action_scale, *m.action_bias);
}

Var PolicyMean(const SacModel& m, const Var& observations) {
  autodiff::NoGradScope no_grad;
  const Conditioning c = Condition(m, SacNetwork::kActor, true);
  return m.actor->Forward(ConcatDefined({observations, c.features}), c.adapter)[0];
}

CriticOutputs<Var> CriticLoss(const SacModel& m, const CriticInputs<Var>& in) {
  // (1) the soft TD target, without a gradient
  const Var y = TdTarget(m, in);
  // (2) both critics towards it
  const std::vector<CriticTermOutputs<Var>> terms =
      CriticTerms(m, {in.observations, in.actions, y});
  return {terms[0].loss + terms[1].loss, terms[0].mean_q, autodiff::Mean(y)};
}

Var TdTarget(const SacModel& m, const CriticInputs<Var>& in) {
  autodiff::NoGradScope no_grad;
  const NextActionOutputs<Var> next = NextAction(m, {in.next_observations, in.next_noise});
  const std::vector<TargetQOutputs<Var>> q_next =
      TargetQs(m, {in.next_observations, next.next_actions});
  return SoftTdTarget(m, {in.rewards, in.discounts, q_next[0].q, q_next[1].q, next.next_log_prob})
      .target;
}

NextActionOutputs<Var> NextAction(const SacModel& m, const NextActionInputs<Var>& in) {
  autodiff::NoGradScope no_grad;
  const SquashedGaussianSample next = SamplePolicy(m, in.next_observations, in.next_noise, true);
  return {next.action, next.log_prob};
}

TargetQOutputs<Var> TargetQ(const SacModel& m, int i, const TargetQInputs<Var>& in) {
  autodiff::NoGradScope no_grad;
  return {CriticForward(*m.target_critics[i], in.next_observations, in.next_actions,
                        Condition(m, kTargetCritic[i], true), /*frozen=*/false)};
}

std::vector<TargetQOutputs<Var>> TargetQs(const SacModel& m, const TargetQInputs<Var>& in) {
  autodiff::NoGradScope no_grad;
  const auto [q1, q2] = BothCritics(m, /*target=*/true, in.next_observations, in.next_actions,
                                    /*no_grad=*/true, /*frozen=*/false);
  return {{q1}, {q2}};
}

SoftTdTargetOutputs<Var> SoftTdTarget(const SacModel& m, const SoftTdTargetInputs<Var>& in) {
  autodiff::NoGradScope no_grad;
  const Var soft_value = autodiff::Minimum(in.q1_next, in.q2_next) - in.next_log_prob * Alpha(m);
  const Var y = in.rewards + autodiff::MulScalar(in.discounts * soft_value, m.discount);
  return {y, autodiff::Mean(y)};
}

CriticTermOutputs<Var> CriticTerm(const SacModel& m, int i, const CriticTermInputs<Var>& in) {
  const Var q = CriticForward(*m.critics[i], in.observations, in.actions,
                              Condition(m, kCritic[i], false), /*frozen=*/false);
  return {autodiff::Mse(q, in.targets), autodiff::Mean(q)};
}

std::vector<CriticTermOutputs<Var>> CriticTerms(const SacModel& m,
                                                const CriticTermInputs<Var>& in) {
  const auto [q1, q2] = BothCritics(m, /*target=*/false, in.observations, in.actions,
                                    /*no_grad=*/false, /*frozen=*/false);
  return {{autodiff::Mse(q1, in.targets), autodiff::Mean(q1)},
          {autodiff::Mse(q2, in.targets), autodiff::Mean(q2)}};
}

ActorOutputs<Var> ActorLoss(const SacModel& m, const PolicyInputs<Var>& in) {
  const SquashedGaussianSample pi = SamplePolicy(m, in.observations, in.noise, false);
  // the critics as constants: the actor loss trains the actor (and the method's actor part)
  const auto [q1, q2] = BothCritics(m, /*target=*/false, in.observations, pi.action,
                                    /*no_grad=*/true, /*frozen=*/true);
  const Var q = autodiff::Minimum(q1, q2);
  return {autodiff::Mean(pi.log_prob * Alpha(m) - q), autodiff::Mean(pi.log_prob)};
}

LogProbOutputs<Var> MeanLogProb(const SacModel& m, const PolicyInputs<Var>& in) {
  autodiff::NoGradScope no_grad;
  return {autodiff::Mean(SamplePolicy(m, in.observations, in.noise, true).log_prob)};
}

TemperatureOutputs<Var> TemperatureLoss(const Var& log_alpha, const TemperatureInputs<Var>& in) {
  return {autodiff::Sum(autodiff::Exp(log_alpha) * in.entropy_gap)};
}

bool CriticsShareAdapter(const SacModel& m, bool target) {
  // no conditioning yet (a method that conditions on inputs has none before its first update)
  if (m.conditioning == nullptr || m.conditioning->empty()) return false;
  const SacNetwork* networks = target ? kTargetCritic : kCritic;
  return SharedAdapterWeights(Condition(m, networks[0], true), Condition(m, networks[1], true)) !=
         nullptr;
}

}  // namespace ctxrl::rl
