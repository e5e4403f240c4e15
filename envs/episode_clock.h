// File: envs/episode_clock.h
//
// The episode bookkeeping every time-limited env shares: whether Step may be called, and
// when the time limit ends the episode (truncation: the MDP itself never terminates here).
#ifndef CTXRL_ENVS_EPISODE_CLOCK_H_
#define CTXRL_ENVS_EPISODE_CLOCK_H_

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "envs/env.h"

namespace ctxrl::envs {

class EpisodeClock {
 public:
  // REQUIRES: max_steps >= 1.
  explicit EpisodeClock(int max_steps) : max_steps_(max_steps) {}

  // At Reset: a new episode starts.
  void Start() {
    steps_ = 0;
    running_ = true;
  }

  // FailedPrecondition (naming `env_name`) before the first Reset or after the last step.
  absl::Status CheckCanStep(absl::string_view env_name) const {
    if (running_) return absl::OkStatus();
    return absl::FailedPreconditionError(
        absl::StrCat(env_name, ": Step called ",
                     steps_ == 0 ? "before Reset" : "after the last step", "; call Reset first"));
  }

  // Counts one step; kLast when it reaches the time limit (the episode is then truncated).
  StepType Advance() {
    ++steps_;
    if (steps_ < max_steps_) return StepType::kMid;
    running_ = false;
    return StepType::kLast;
  }

 private:
  int max_steps_;
  int steps_ = 0;
  bool running_ = false;  // between a Reset and the episode's last step
};

}  // namespace ctxrl::envs

#endif  // CTXRL_ENVS_EPISODE_CLOCK_H_
