// File: envs/vector_env.h
//
// VectorEnv steps N instances of one environment together, instance i under context i (one
// per context of a set; DMASH's SyncVectorEnv with autoreset disabled, docs/protocol.md). All
// six envs have fixed episode lengths, so the episodes of all instances start and end
// together: Reset resets all of them and Step advances all of them; a vector step whose
// instances disagree on the step type is an error.
//
// Seeding: instance i's e-th episode (e counts Resets of this VectorEnv, from 0) uses
// EpisodeSeed(run_seed, set_stream, i, e), so every instance of every set of every run gets
// its own, reproducible initial-state sequence (docs/decisions.md; the reference seeds all envs
// alike). Results do not depend on the number of threads.
//
//   CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<VectorEnv> envs,
//                          VectorEnv::CreateForContextSet("di", ContextSetKind::kTrain, seed));
//   CTXRL_RETURN_IF_ERROR(envs->Reset());
//   while (!envs->timestep().last()) {
//     CTXRL_RETURN_IF_ERROR(envs->Step(actions));  // [num_envs * action_dim]
//     Use(envs->timestep().observations);          // [num_envs, observation_dim]
//   }
#ifndef CTXRL_ENVS_VECTOR_ENV_H_
#define CTXRL_ENVS_VECTOR_ENV_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "envs/context_sets.h"
#include "envs/env.h"
#include "envs/internal/thread_pool.h"

namespace ctxrl::envs {

struct VectorEnvOptions {
  // Threads that step the instances (the calling thread included); 1 steps them in order on
  // the calling thread. For DI / ODE a step costs tens of ns, so 1 is fastest; threads pay off
  // for MuJoCo envs.
  int num_threads = 1;
};

// The TimeSteps of all instances after a Reset or Step, row i for instance i.
struct VectorTimeStep {
  StepType type = StepType::kFirst;  // shared by all instances
  int num_envs = 0;
  int observation_dim = 0;
  std::vector<double> observations;  // [num_envs, observation_dim], row-major
  std::vector<double> rewards;       // [num_envs]; 0 after Reset
  std::vector<double> discounts;     // [num_envs]; 0 at a terminal state, else 1
  // [num_envs]; 0 or 1 (bytes, not vector<bool>, so that instances on different threads
  // write disjoint memory)
  std::vector<uint8_t> terminated;
  std::vector<uint8_t> truncated;  // [num_envs]; 0 or 1

  bool last() const { return type == StepType::kLast; }
  // Row i of observations: [observation_dim]. REQUIRES: 0 <= i < num_envs.
  absl::Span<const double> observation(int i) const;
};

// The seed of episode `episode` of instance `index` in set `set_stream` of run `run_seed`:
// Rng(run_seed, set_stream).Fork(index).Fork(episode).NextU64().
uint64_t EpisodeSeed(uint64_t run_seed, uint64_t set_stream, int index, int64_t episode);

// What a VectorEnv's future depends on beyond its construction arguments. Environments are
// deterministic in their reset seed and actions (env.h), so the seeds of the latest reset and
// the actions stepped since restore every instance bit for bit, whatever its simulator keeps.
struct VectorEnvState {
  int64_t episodes_started = 0;
  bool reset = false;                // a Reset or ResetWithSeeds happened
  std::vector<uint64_t> reset_seeds;  // [num_envs], of the latest one
  std::vector<double> actions;        // [steps since then, num_envs, action_dim], row-major
};

class VectorEnv {
 public:
  // One `env_name` instance per context (MakeEnv, then SetContext(contexts[i])); the env's
  // library must be linked into the binary (registry.h). Errors:
  // MakeEnv's (NotFound for an unknown name), SetContext's prefixed with the instance index,
  // InvalidArgument for an empty `contexts` or num_threads < 1.
  static absl::StatusOr<std::unique_ptr<VectorEnv>> Create(absl::string_view env_name,
                                                           std::vector<Context> contexts,
                                                           uint64_t run_seed, uint64_t set_stream,
                                                           VectorEnvOptions options = {});

  // The instances of MakeContextSet(env_name, kind, num_instances), with set_stream = kind's
  // value (train 0, eval_in 1, eval_out 2). Errors: Create's and MakeContextSet's.
  static absl::StatusOr<std::unique_ptr<VectorEnv>> CreateForContextSet(
      absl::string_view env_name, ContextSetKind kind, uint64_t run_seed,
      VectorEnvOptions options = {}, int num_instances = 20);

  int num_envs() const { return static_cast<int>(envs_.size()); }
  const EnvSpec& spec() const { return envs_.front()->spec(); }
  // The completed context of each instance, [num_envs].
  const std::vector<Context>& contexts() const { return contexts_; }
  // The explicit context of every instance for context-aware methods: the raw values of all
  // context parameters in spec (Table 1) order, [num_envs, spec().context_parameters.size()],
  // row-major.
  std::vector<double> ContextMatrix() const;
  // Episodes started so far (the number of Resets).
  int64_t episodes_started() const { return episode_; }
  // The latest Reset or Step result. Before the first Reset: empty rows.
  const VectorTimeStep& timestep() const { return timestep_; }
  // Instance i, for inspection. REQUIRES: 0 <= i < num_envs().
  const Env& env(int i) const;

  // Resets every instance with its EpisodeSeed for the next episode. An instance's error is
  // returned with its index and context prepended; the VectorEnv must then be Reset again.
  absl::Status Reset();
  // Resets instance i with seeds[i] (does not advance the episode counter). InvalidArgument
  // if seeds.size() != num_envs(); instance errors as Reset.
  absl::Status ResetWithSeeds(absl::Span<const uint64_t> seeds);

  // Steps every instance; `actions` is [num_envs, action_dim], row-major. InvalidArgument for
  // a wrong size (nothing is stepped then); FailedPrecondition before Reset or after the last
  // step; an instance's error (e.g. InvalidArgument for its NaN action, Internal from a
  // diverged simulation) with its index and context prepended, after which the VectorEnv must
  // be Reset; Internal if the instances' episodes did not end at the same step.
  absl::Status Step(absl::Span<const double> actions);

  // This env's state, and back: Restore, on a VectorEnv created with the same arguments,
  // replays the latest reset and the actions since, leaving every instance, the timestep and
  // the episode counter as they were. InvalidArgument for a state of another shape; the
  // errors of Reset and Step.
  VectorEnvState State() const;
  absl::Status Restore(const VectorEnvState& state);

 private:
  VectorEnv(std::vector<std::unique_ptr<Env>> envs, std::vector<Context> contexts,
            uint64_t run_seed, uint64_t set_stream, int num_threads);

  // Runs fn(i) for every instance, writes instance results into timestep_, and combines the
  // instance errors.
  absl::Status RunAll(const std::function<absl::StatusOr<TimeStep>(int)>& fn);

  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<Context> contexts_;
  uint64_t run_seed_;
  uint64_t set_stream_;
  internal::ThreadPool pool_;
  VectorTimeStep timestep_;
  std::vector<absl::Status> statuses_;  // [num_envs], per-instance result of the last call
  std::vector<StepType> types_;         // [num_envs]
  int64_t episode_ = 0;
  bool running_ = false;
  VectorEnvState replay_;  // what State returns but the counter, kept up to date
};

}  // namespace ctxrl::envs

#endif  // CTXRL_ENVS_VECTOR_ENV_H_
