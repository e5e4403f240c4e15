// File: rl/acting_env.h
//
// Where the policy acts, for training and evaluation alike: an ActingEnv is a vector env with
// each instance's acting window (rl/acting_windows.h), true context and episode-start flag;
// an ActingLoop is the one act / step / push-window loop over it, and the episode start that
// pads the windows or fills them by a warm-up rollout (docs/protocol.md, "context windows").
//
//   ActingEnv acting = MakeActingEnv(std::move(env), agent->window(), context_ranges);
//   ActingLoop loop(agent.get(), &random_actions, config.context_warm_up());
//   CTXRL_RETURN_IF_ERROR(loop.BeginEpisodes(acting, ActMode::kStochastic, reset));
//   while (!acting.env->timestep().last()) {
//     CTXRL_RETURN_IF_ERROR(loop.Step(acting, ActMode::kStochastic, sink));
//   }
#ifndef CTXRL_RL_ACTING_ENV_H_
#define CTXRL_RL_ACTING_ENV_H_

#include <functional>
#include <memory>
#include <vector>

#include "absl/status/status.h"
#include "base/rng.h"
#include "envs/context_sets.h"
#include "envs/vector_env.h"
#include "rl/acting_windows.h"
#include "rl/agent.h"
#include "rl/replay_buffer.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {

// A vector env the policy acts in, with the acting windows and true contexts of its instances.
struct ActingEnv {
  std::unique_ptr<envs::VectorEnv> env;
  std::unique_ptr<ActingWindows> windows;
  tensor::Tensor contexts;     // [num_envs, context_dim]; undefined without an explicit context
  std::vector<char> at_start;  // [num_envs]: the next step is the first after a reset
};

// `env` with windows of `window` transitions (sized by its spec) and, for an env with an
// explicit context (`context_ranges` non-empty, envs::ContextRanges), each instance's context
// vector. The windows are unpadded until BeginEpisodes. REQUIRES: env non-null, window >= 0.
ActingEnv MakeActingEnv(std::unique_ptr<envs::VectorEnv> env, int window,
                        const std::vector<envs::ContextRange>& context_ranges);

// What the policy and the method read for the current step of `acting`, one row per
// instance: observations [num_envs, observation_dim], context_indices 0 .. num_envs - 1, the
// true contexts, the windows. REQUIRES: the windows are filled (BeginEpisodes).
TransitionBatch ActingInputs(const ActingEnv& acting);

// How actions are chosen.
enum class ActMode {
  kRandom,        // uniformly within the action bounds, from the loop's random stream
  kStochastic,    // the agent's exploring policy (collecting)
  kDeterministic  // the agent's deterministic policy (evaluation)
};

// Resets the instances of an acting env for an episode: reset(0) first, reset(1) after the
// warm-up rollout.
using EpisodeReset = std::function<absl::Status(int)>;

// Called for every instance's transition of a vector step: (instance, transition, truncated).
using TransitionSink = std::function<void(int, const TransitionView&, bool)>;

// Acts for one agent in acting envs.
class ActingLoop {
 public:
  // kRandom draws from `random_actions`; null: kRandom is never asked for. With
  // `context_warm_up`, BeginEpisodes fills a window by a rollout instead of padding. REQUIRES:
  // agent non-null; agent and random_actions outlive the loop.
  ActingLoop(Agent* agent, Rng* random_actions, bool context_warm_up)
      : agent_(agent), random_actions_(random_actions), context_warm_up_(context_warm_up) {}

  // Actions [num_envs * action_dim], row-major, for the current observations of `acting`.
  // REQUIRES: a random stream for kRandom.
  std::vector<double> Actions(const ActingEnv& acting, ActMode mode);

  // A vector step of `acting` in `mode`: each instance's transition (its `first` flag from
  // at_start, which it clears) pushed into its window and handed to `sink` (if any). The env's
  // errors.
  absl::Status Step(ActingEnv& acting, ActMode mode, const TransitionSink& sink);

  // Resets `acting` by `reset` and sets at_start; with a window, pads it, or with the warm-up
  // fills it by a K-step rollout in `mode` (shorter if the episode ends) followed by reset(1).
  // The reset's and the env's errors.
  absl::Status BeginEpisodes(ActingEnv& acting, ActMode mode, const EpisodeReset& reset);

 private:
  Agent* agent_;
  Rng* random_actions_;
  bool context_warm_up_;
};

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_ACTING_ENV_H_
