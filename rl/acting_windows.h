// File: rl/acting_windows.h
//
// What a policy conditions on while acting: for every instance of a vector env, the last K
// transitions of its current episode, oldest first — the window *before* the transition about
// to be taken (docs/protocol.md, "context windows"). At an episode start the window is K
// padding tokens (the first observation as both s and s', zero action and reward, as the
// replay buffer pads) or the episode's warm-up rollout. One structure serves the training env
// and the evaluation envs; the replay buffer stores the same tokens as each episode's prefix.
//
//   ActingWindows windows(/*num_envs=*/20, /*window=*/24, obs_dim, act_dim);
//   windows.Pad(i, first_observation);
//   windows.Push(i, {obs, action, reward, next_obs, 1.0});
//   windows.Fill(batch);  // batch.window_* = [20, 24, ...]
#ifndef CTXRL_RL_ACTING_WINDOWS_H_
#define CTXRL_RL_ACTING_WINDOWS_H_

#include <deque>
#include <vector>

#include "absl/types/span.h"
#include "rl/replay_buffer.h"
#include "rl/replay_state.pb.h"

namespace ctxrl::rl {

class ActingWindows {
 public:
  // REQUIRES: num_envs >= 1, window >= 0, dims >= 1. With window 0 every call is a no-op.
  ActingWindows(int num_envs, int window, int observation_dim, int action_dim);

  int window() const { return k_; }
  // Replaces instance i's window by K padding tokens built from `first_observation`.
  void Pad(int i, absl::Span<const double> first_observation);
  // Appends a transition of instance i, dropping its oldest token.
  void Push(int i, const TransitionView& transition);
  // Instance i's tokens as replay prefix views, oldest first (valid while this object is
  // unchanged): an episode's warm-up, for MultiContextReplayBuffer::StartEpisode.
  std::vector<TransitionView> Views(int i) const;
  // Writes batch.window_* as [num_envs, K, dim] tensors (window_firsts included; nothing when
  // K = 0).
  // REQUIRES: every instance was padded (each holds K tokens).
  void Fill(TransitionBatch& batch) const;

  // Every instance's tokens, and back (on windows made with the same sizes). InvalidArgument
  // naming the instance for a state of other sizes (nothing is changed then).
  void SaveState(ActingWindowsState* state) const;
  absl::Status RestoreState(const ActingWindowsState& state);

 private:
  struct Token {
    std::vector<double> observation, action, next_observation;
    double reward = 0.0;
    bool first = false;
  };
  int k_, o_, a_;
  std::vector<std::deque<Token>> tokens_;  // [num_envs]
};

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_ACTING_WINDOWS_H_
