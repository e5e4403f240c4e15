#include "envs/fake_env.h"

#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "base/rng.h"
#include "base/status_macros.h"

namespace ctxrl::envs {

FakeEnv::FakeEnv(FakeEnvOptions options) : options_(std::move(options)) {
  CTXRL_CHECK_GT(options_.observation_dim, 0) << "FakeEnv observation_dim";
  CTXRL_CHECK_GT(options_.action_dim, 0) << "FakeEnv action_dim";
  CTXRL_CHECK_GT(options_.episode_length, 0) << "FakeEnv episode_length";
  const double inf = std::numeric_limits<double>::infinity();
  const auto obs_dim = static_cast<size_t>(options_.observation_dim);
  const auto act_dim = static_cast<size_t>(options_.action_dim);
  spec_.name = options_.name;
  spec_.observation = {options_.observation_dim, std::vector<double>(obs_dim, -inf),
                       std::vector<double>(obs_dim, inf)};
  spec_.action = {options_.action_dim, std::vector<double>(act_dim, -1.0),
                  std::vector<double>(act_dim, 1.0)};
  spec_.max_episode_steps = options_.episode_length;
  spec_.context_parameters = {{"gain", 1.0, 0.0, inf, /*min_exclusive=*/true, {}}};
  context_ = CompleteContext(spec_, Context{}).value();
}

absl::Status FakeEnv::SetContext(const Context& context) {
  CTXRL_ASSIGN_OR_RETURN(context_, CompleteContext(spec_, context));
  return absl::OkStatus();
}

absl::StatusOr<TimeStep> FakeEnv::Reset(uint64_t seed) {
  reset_seeds_.push_back(seed);
  gain_ = context_.Get("gain", 1.0);
  Rng rng(seed);
  observation_.resize(static_cast<size_t>(options_.observation_dim));
  for (double& x : observation_) x = rng.Uniform(-1.0, 1.0);
  steps_ = 0;
  running_ = true;
  TimeStep timestep;
  timestep.observation = observation_;
  return timestep;
}

absl::StatusOr<TimeStep> FakeEnv::Step(absl::Span<const double> action) {
  if (!running_) return absl::FailedPreconditionError(absl::StrCat(spec_.name, ": not running"));
  CTXRL_RETURN_IF_ERROR(ValidateAction(spec_, action));
  ++steps_;
  if (steps_ == options_.fail_at_step) {
    running_ = false;
    return absl::InternalError(absl::StrCat(spec_.name, ": injected failure at step ", steps_));
  }
  std::vector<double> clipped(action.size());
  ClipToBounds(spec_.action, action, absl::MakeSpan(clipped));
  TimeStep timestep;
  timestep.type = StepType::kMid;
  for (double a : clipped) timestep.reward += a;
  for (size_t i = 0; i < observation_.size(); ++i) {
    observation_[i] += gain_ * clipped[i % clipped.size()];
  }
  timestep.observation = observation_;
  ++total_steps_;
  if (steps_ == options_.terminate_at_step) {
    timestep.type = StepType::kLast;
    timestep.terminated = true;
    timestep.discount = 0.0;
    running_ = false;
  } else if (steps_ >= options_.episode_length) {
    timestep.type = StepType::kLast;
    timestep.truncated = true;
    running_ = false;
  }
  return timestep;
}

}  // namespace ctxrl::envs
