#include "envs/double_integrator.h"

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

EnvSpec MakeSpec(DoubleIntegrator::Variant variant) {
  EnvSpec spec;
  spec.name = variant == DoubleIntegrator::Variant::kFrictionless ? "di" : "di_friction";
  spec.observation = {4, {-1.0, -1.0, -1.0, -1.0}, {1.0, 1.0, 1.0, 1.0}};
  spec.action = {2, {-1.0, -1.0}, {1.0, 1.0}};
  spec.max_episode_steps = DoubleIntegrator::kMaxEpisodeSteps;
  // domains as in the reference env (_context_low/_context_high), mass strictly positive
  ContextParameter mass{"mass", 1.0, 0.0, kInf, /*min_exclusive=*/true, {}};
  if (variant == DoubleIntegrator::Variant::kFrictionless) {
    ContextParameter action_factor{"action_factor", 1.0, -1.0, 1.0, false, {-1.0, 1.0}};
    spec.context_parameters = {mass, action_factor};
  } else {
    ContextParameter friction{"friction", 1.0, 0.0, kInf, false, {}};
    spec.context_parameters = {mass, friction};
  }
  return spec;
}

}  // namespace

DoubleIntegrator::DoubleIntegrator(Variant variant) : variant_(variant), spec_(MakeSpec(variant)) {
  absl::StatusOr<Context> defaults = CompleteContext(spec_, Context{});
  CTXRL_CHECK(defaults.ok()) << defaults.status().ToString();
  context_ = *std::move(defaults);
  friction_ = variant == Variant::kFrictionless ? 0.0 : 1.0;
}

absl::Status DoubleIntegrator::SetContext(const Context& context) {
  CTXRL_ASSIGN_OR_RETURN(context_, CompleteContext(spec_, context));
  return absl::OkStatus();
}

absl::StatusOr<TimeStep> DoubleIntegrator::Reset(uint64_t seed) {
  mass_ = context_.Get("mass", 1.0);
  action_factor_ = context_.Get("action_factor", 1.0);
  if (variant_ == Variant::kFriction) friction_ = context_.Get("friction", 1.0);

  // start in a corner: resample U(-1, 1)^2 while either coordinate is in [-0.8, 0.8]
  Rng rng(seed);
  do {
    position_ = {rng.Uniform(-1.0, 1.0), rng.Uniform(-1.0, 1.0)};
  } while (std::abs(position_[0]) <= kCornerThreshold ||
           std::abs(position_[1]) <= kCornerThreshold);
  velocity_ = {0.0, 0.0};
  clock_.Start();
  return MakeTimeStep(StepType::kFirst, 0.0);
}

absl::StatusOr<TimeStep> DoubleIntegrator::Step(absl::Span<const double> action) {
  CTXRL_RETURN_IF_ERROR(clock_.CheckCanStep(spec_.name));
  CTXRL_RETURN_IF_ERROR(ValidateAction(spec_, action));
  std::array<double, 2> clipped;
  ClipToBounds(spec_.action, action, absl::MakeSpan(clipped));

  const double decay = 1.0 - kDt * friction_ / mass_;
  for (int i = 0; i < 2; ++i) {
    const double force = std::clamp(clipped[i] * action_factor_, -1.0, 1.0);
    position_[i] += velocity_[i] * kDt;  // old velocity
    velocity_[i] = velocity_[i] * decay + force / mass_ * kDt;
    position_[i] = std::clamp(position_[i], -1.0, 1.0);
    velocity_[i] = std::clamp(velocity_[i], -1.0, 1.0);
  }
  const double reward = std::hypot(position_[0], position_[1]) <= kGoalThreshold ? 1.0 : 0.0;

  const StepType type = clock_.Advance();
  TimeStep timestep = MakeTimeStep(type, reward);
  timestep.truncated = type == StepType::kLast;  // the time limit, never a terminal state
  return timestep;
}

TimeStep DoubleIntegrator::MakeTimeStep(StepType type, double reward) const {
  TimeStep timestep;
  timestep.type = type;
  timestep.reward = reward;
  timestep.discount = 1.0;
  timestep.observation = {position_[0], position_[1], velocity_[0], velocity_[1]};
  return timestep;
}

std::unique_ptr<Env> MakeDoubleIntegrator() {
  return std::make_unique<DoubleIntegrator>(DoubleIntegrator::Variant::kFrictionless);
}

std::unique_ptr<Env> MakeDoubleIntegratorFriction() {
  return std::make_unique<DoubleIntegrator>(DoubleIntegrator::Variant::kFriction);
}

CTXRL_REGISTER_ENV("di",
                   []() -> absl::StatusOr<std::unique_ptr<Env>> { return MakeDoubleIntegrator(); });
CTXRL_REGISTER_ENV("di_friction", []() -> absl::StatusOr<std::unique_ptr<Env>> {
  return MakeDoubleIntegratorFriction();
});

}  // namespace ctxrl::envs
