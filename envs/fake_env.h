// File: envs/fake_env.h (testonly)
//
// A configurable fake environment for testing code that drives envs (VectorEnv, the
// registry, training loops), after acme's fakes. It is not registered by name.
//
// Dynamics: the observation starts at U(-1, 1)^observation_dim drawn from the Reset seed and
// moves by obs[i] += gain * action[i % action_dim] per step (action clipped to [-1, 1]);
// the reward is the sum of the clipped action. Context: `gain` (default 1, in (0, inf)).
// Episodes last `episode_length` steps (truncated), or end early with a terminal state
// (discount 0) at `terminate_at_step`; `fail_at_step` makes that Step return Internal.
#ifndef CTXRL_ENVS_FAKE_ENV_H_
#define CTXRL_ENVS_FAKE_ENV_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "envs/env.h"

namespace ctxrl::envs {

struct FakeEnvOptions {
  std::string name = "fake";
  int observation_dim = 3;
  int action_dim = 2;
  int episode_length = 10;
  int terminate_at_step = -1;  // 1-based step that ends the episode as terminal; -1: never
  int fail_at_step = -1;       // 1-based step at which Step returns Internal; -1: never
};

class FakeEnv : public Env {
 public:
  explicit FakeEnv(FakeEnvOptions options = {});

  const EnvSpec& spec() const override { return spec_; }
  absl::Status SetContext(const Context& context) override;
  const Context& context() const override { return context_; }
  absl::StatusOr<TimeStep> Reset(uint64_t seed) override;
  absl::StatusOr<TimeStep> Step(absl::Span<const double> action) override;

  // For assertions: the seeds of all Resets so far, and the number of successful Steps.
  const std::vector<uint64_t>& reset_seeds() const { return reset_seeds_; }
  int total_steps() const { return total_steps_; }

 private:
  FakeEnvOptions options_;
  EnvSpec spec_;
  Context context_;
  double gain_ = 1.0;
  std::vector<double> observation_;
  std::vector<uint64_t> reset_seeds_;
  int steps_ = 0;
  int total_steps_ = 0;
  bool running_ = false;
};

}  // namespace ctxrl::envs

#endif  // CTXRL_ENVS_FAKE_ENV_H_
