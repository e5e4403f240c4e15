// Rolls out a random or zero policy in one environment under one context and prints the
// per-episode returns and the env steps per second.
//
//   bazel run //envs:rollout -- --env=di --context=mass=0.5,action_factor=-1 --episodes=3
//   bazel run //envs:rollout -- --env=ode --policy=zero --seed=7
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/strings/str_format.h"
#include "base/command_line.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "envs/env.h"
#include "envs/registry.h"

ABSL_FLAG(std::string, env, "di", "registered environment name");
ABSL_FLAG(std::string, context, "", "context as name=value pairs, e.g. mass=0.5,action_factor=-1");
ABSL_FLAG(int, episodes, 3, "episodes to play, >= 1");
ABSL_FLAG(std::string, policy, "random", "'random' (uniform in the action bounds) or 'zero'");
ABSL_FLAG(uint64_t, seed, 0, "seed of the env resets and of the random policy");

namespace ctxrl::envs {
namespace {

absl::Status Run() {
  const int episodes = absl::GetFlag(FLAGS_episodes);
  const std::string policy = absl::GetFlag(FLAGS_policy);
  const uint64_t seed = absl::GetFlag(FLAGS_seed);
  if (episodes < 1) {
    return absl::InvalidArgumentError(absl::StrFormat("--episodes=%d; expected >= 1", episodes));
  }
  if (policy != "random" && policy != "zero") {
    return absl::InvalidArgumentError(
        absl::StrFormat("--policy=%s; expected 'random' or 'zero'", policy));
  }
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<Env> env, MakeEnv(absl::GetFlag(FLAGS_env)));
  CTXRL_ASSIGN_OR_RETURN(Context context, ParseContext(absl::GetFlag(FLAGS_context)));
  CTXRL_RETURN_IF_ERROR(env->SetContext(context));
  const EnvSpec& spec = env->spec();
  std::printf("env %s  context %s  policy %s  seed %llu\n", spec.name.c_str(),
              env->context().ToString().c_str(), policy.c_str(),
              static_cast<unsigned long long>(seed));

  std::vector<double> action(static_cast<size_t>(spec.action.dim), 0.0);
  int64_t total_steps = 0;
  double total_return = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int e = 0; e < episodes; ++e) {
    const Rng episode_rng = Rng(seed).Fork(static_cast<uint64_t>(e));
    Rng action_rng = episode_rng.Fork(1);
    CTXRL_ASSIGN_OR_RETURN(TimeStep ts, env->Reset(episode_rng.Fork(0).NextU64()));
    double episode_return = 0.0;
    int steps = 0;
    while (!ts.last()) {
      if (policy == "random") {
        for (size_t i = 0; i < action.size(); ++i) {
          action[i] = action_rng.Uniform(spec.action.minimum[i], spec.action.maximum[i]);
        }
      }
      CTXRL_ASSIGN_OR_RETURN(ts, env->Step(action));
      episode_return += ts.reward;
      ++steps;
    }
    std::printf("episode %d  return %.4f  steps %d  %s\n", e, episode_return, steps,
                ts.truncated ? "truncated" : "terminated");
    total_steps += steps;
    total_return += episode_return;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("mean return %.4f over %d episodes; %lld steps in %.3f s = %.0f steps/s\n",
              total_return / episodes, episodes, static_cast<long long>(total_steps), seconds,
              seconds > 0 ? static_cast<double>(total_steps) / seconds : 0.0);
  return absl::OkStatus();
}

}  // namespace
}  // namespace ctxrl::envs

int main(int argc, char** argv) {
  return ctxrl::RunMain(argc, argv, "rollout",
                        "plays random or zero actions in one env under one context and prints "
                        "each episode's return; usage: rollout [--env=di] "
                        "[--context=mass=0.5,action_factor=-1] [--episodes=3] [--policy=zero]",
                        ctxrl::envs::Run);
}
