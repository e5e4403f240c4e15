#include "rl/acting_env.h"

#include <utility>

#include "base/check.h"
#include "base/status_macros.h"

namespace ctxrl::rl {

ActingEnv MakeActingEnv(std::unique_ptr<envs::VectorEnv> env, int window,
                        const std::vector<envs::ContextRange>& context_ranges) {
  ActingEnv acting;
  const int n = env->num_envs();
  const envs::EnvSpec& spec = env->spec();
  acting.windows =
      std::make_unique<ActingWindows>(n, window, spec.observation.dim, spec.action.dim);
  if (!context_ranges.empty()) {
    const int64_t c = static_cast<int64_t>(context_ranges.size());
    acting.contexts = tensor::Tensor::Empty({n, c});
    for (int i = 0; i < n; ++i) {
      const std::vector<double> values = envs::ContextVector(context_ranges, env->contexts()[i]);
      for (int64_t j = 0; j < c; ++j) acting.contexts[i * c + j] = static_cast<float>(values[j]);
    }
  }
  acting.env = std::move(env);
  return acting;
}

TransitionBatch ActingInputs(const ActingEnv& acting) {
  TransitionBatch inputs;
  const envs::VectorTimeStep& ts = acting.env->timestep();
  inputs.observations = tensor::Tensor::Empty({ts.num_envs, ts.observation_dim});
  for (int64_t i = 0; i < inputs.observations.size(); ++i) {
    inputs.observations[i] = static_cast<float>(ts.observations[i]);
  }
  inputs.context_indices.resize(ts.num_envs);
  for (int i = 0; i < ts.num_envs; ++i) inputs.context_indices[i] = i;
  inputs.contexts = acting.contexts;
  acting.windows->Fill(inputs);
  return inputs;
}

std::vector<double> ActingLoop::Actions(const ActingEnv& acting, ActMode mode) {
  const int n = acting.env->num_envs();
  const envs::BoundedSpec& bounds = acting.env->spec().action;
  const int act_dim = bounds.dim;
  std::vector<double> actions(static_cast<size_t>(n) * act_dim);
  if (mode == ActMode::kRandom) {
    CTXRL_CHECK(random_actions_ != nullptr) << "ActingLoop: kRandom without a random stream";
    // uniformly random actions before learning starts
    for (size_t k = 0; k < actions.size(); ++k) {
      const int j = static_cast<int>(k % act_dim);
      actions[k] = random_actions_->Uniform(bounds.minimum[j], bounds.maximum[j]);
    }
    return actions;
  }
  const tensor::Tensor a = agent_->Act(ActingInputs(acting), mode == ActMode::kDeterministic);
  for (int64_t k = 0; k < a.size(); ++k) actions[k] = a[k];
  return actions;
}

absl::Status ActingLoop::Step(ActingEnv& acting, ActMode mode, const TransitionSink& sink) {
  const int obs_dim = acting.env->spec().observation.dim;
  const int act_dim = acting.env->spec().action.dim;
  const std::vector<double> actions = Actions(acting, mode);
  // the observations before the step: copy, the env overwrites its timestep
  const std::vector<double> observations = acting.env->timestep().observations;
  CTXRL_RETURN_IF_ERROR(acting.env->Step(actions));
  const envs::VectorTimeStep& ts = acting.env->timestep();
  for (int i = 0; i < acting.env->num_envs(); ++i) {
    TransitionView transition;
    transition.observation = absl::MakeConstSpan(&observations[i * obs_dim], obs_dim);
    transition.action = absl::MakeConstSpan(&actions[i * act_dim], act_dim);
    transition.reward = ts.rewards[i];
    transition.next_observation = ts.observation(i);
    transition.discount = ts.discounts[i];
    transition.first = acting.at_start[static_cast<size_t>(i)] != 0;
    acting.at_start[static_cast<size_t>(i)] = 0;
    acting.windows->Push(i, transition);
    if (sink) sink(i, transition, ts.truncated[i] != 0);
  }
  return absl::OkStatus();
}

absl::Status ActingLoop::BeginEpisodes(ActingEnv& acting, ActMode mode, const EpisodeReset& reset) {
  CTXRL_RETURN_IF_ERROR(reset(0));
  acting.at_start.assign(static_cast<size_t>(acting.env->num_envs()), 1);
  if (acting.windows->window() == 0) return absl::OkStatus();
  for (int i = 0; i < acting.env->num_envs(); ++i) {
    acting.windows->Pad(i, acting.env->timestep().observation(i));
  }
  if (!context_warm_up_) return absl::OkStatus();
  // warm-up: K steps in the same contexts fill the window, then the real episode starts
  for (int k = 0; k < acting.windows->window() && !acting.env->timestep().last(); ++k) {
    CTXRL_RETURN_IF_ERROR(Step(acting, mode, nullptr));
  }
  CTXRL_RETURN_IF_ERROR(reset(1));
  acting.at_start.assign(static_cast<size_t>(acting.env->num_envs()), 1);
  return absl::OkStatus();
}

}  // namespace ctxrl::rl
