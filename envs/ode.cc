#include "envs/ode.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "envs/registry.h"

namespace ctxrl::envs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

EnvSpec MakeSpec() {
  EnvSpec spec;
  spec.name = "ode";
  spec.observation = {1, {-Ode::kMaxAbsX}, {Ode::kMaxAbsX}};
  spec.action = {2, {-1.0, -1.0}, {1.0, 1.0}};
  spec.max_episode_steps = Ode::kMaxEpisodeSteps;
  spec.context_parameters = {{"c0", 1.0, -kInf, kInf, false, {}},
                             {"c1", 0.0, -kInf, kInf, false, {}}};
  return spec;
}

}  // namespace

Ode::Ode() : spec_(MakeSpec()) {
  absl::StatusOr<Context> defaults = CompleteContext(spec_, Context{});
  CTXRL_CHECK(defaults.ok()) << defaults.status().ToString();
  context_ = *std::move(defaults);
}

absl::Status Ode::SetContext(const Context& context) {
  CTXRL_ASSIGN_OR_RETURN(context_, CompleteContext(spec_, context));
  return absl::OkStatus();
}

double Ode::Reward(double x) {
  const double s = std::abs(x);
  // Beukman's bounded reward: 1 / (i + 1) inside the i-th bound
  constexpr double kBounds[] = {0.05, 0.1, 0.2, 0.5};
  for (int i = 0; i < 4; ++i) {
    if (s < kBounds[i]) return 1.0 / (i + 1);
  }
  return s < 2.0 ? 0.05 : 0.0;
}

absl::StatusOr<TimeStep> Ode::Reset(uint64_t seed) {
  c0_ = context_.Get("c0", 1.0);
  c1_ = context_.Get("c1", 0.0);
  Rng rng(seed);
  x_ = rng.Uniform(-1.0, 1.0);
  clock_.Start();
  return MakeTimeStep(StepType::kFirst, 0.0);
}

absl::StatusOr<TimeStep> Ode::Step(absl::Span<const double> action) {
  CTXRL_RETURN_IF_ERROR(clock_.CheckCanStep(spec_.name));
  CTXRL_RETURN_IF_ERROR(ValidateAction(spec_, action));
  double a[2];
  ClipToBounds(spec_.action, action, absl::MakeSpan(a));

  // Re(c0 a + c1 a^2) for a = a0 + i a1
  const double xdot = c0_ * a[0] + c1_ * (a[0] * a[0] - a[1] * a[1]);
  x_ = std::clamp(x_ + xdot * kDt, -kMaxAbsX, kMaxAbsX);
  const double reward = Reward(x_);

  const StepType type = clock_.Advance();
  TimeStep timestep = MakeTimeStep(type, reward);
  timestep.truncated = type == StepType::kLast;  // the time limit, never a terminal state
  return timestep;
}

TimeStep Ode::MakeTimeStep(StepType type, double reward) const {
  TimeStep timestep;
  timestep.type = type;
  timestep.reward = reward;
  timestep.discount = 1.0;
  timestep.observation = {x_};
  return timestep;
}

std::unique_ptr<Env> MakeOde() { return std::make_unique<Ode>(); }

CTXRL_REGISTER_ENV("ode", []() -> absl::StatusOr<std::unique_ptr<Env>> { return MakeOde(); });

}  // namespace ctxrl::envs
