// File: eval/oracle/evaluation.h
//
// The trainer's evaluation protocol (rl/trainer.cc, docs/protocol.md "Evaluation"), replayed
// for a controller that is told each context: the same context sets, the same number of
// episodes per context, and the same start states, so that an oracle's AER is measured on the
// very episodes a learner of that run is scored on.
//
// Start states. The trainer seeds its evaluation envs with
//   eval_seed = MixBits(run_seed ^ 0x6576616c5f736565)          (Trainer::Setup)
// and resets instance i (context i) of set s (stream 0 train, 1 eval_in, 2 eval_out) for
// reset k of episode e of its n-th evaluation with
//   EpisodeSeed(eval_seed, s, i, n * R * E + R * e + k)          (Trainer::Evaluate)
// where E is eval_episodes and R the resets per episode: 2 when the learner has a context
// window and SacConfig.context_warm_up is on (reset k = 0 starts the K-step warm-up rollout,
// k = 1 the episode), else 1. An env's Reset is a function of its context and seed alone, so
// the start state of an evaluation episode is that of its last reset, whatever the warm-up
// did; the oracle plays no warm-up. eval_seed is the trainer's rl::EvaluationSeed;
// //eval/oracle:trainer_seeding_test checks the whole rule against rl::Train, episode for
// episode. The episodes do not depend on EvaluationConfig.side_by_side
// (the trainer seeds each copy as if the episodes ran one after another).
#ifndef CTXRL_EVAL_ORACLE_EVALUATION_H_
#define CTXRL_EVAL_ORACLE_EVALUATION_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "envs/context_sets.h"
#include "envs/env.h"
#include "eval/oracle/controller.h"

namespace ctxrl::eval::oracle {

// Which of a run's evaluations to replay.
struct EvaluationProtocol {
  // The run's seed (--seed of //rl:train).
  uint64_t run_seed = 0;
  // 0-based index of the evaluation in the run: 0 is the step-0 evaluation; with the default
  // schedule (100 000 steps, eval_every 5 000) the last, at step 100 000, is 20.
  int evaluation_index = 20;
  // The learner plays a warm-up rollout before each episode (2 resets per episode): methods
  // with a context window and context_warm_up (the DMA family, K = 24 on DI and ODE). False:
  // one reset per episode (DR, Concat, DA, or context_warm_up: false).
  bool warm_up = true;
  // EvaluationConfig.episodes (the paper's n_e), >= 1.
  int episodes_per_context = 10;
};

// InvalidArgument naming the field for evaluation_index < 0 or episodes_per_context < 1.
absl::Status ValidateEvaluationProtocol(const EvaluationProtocol& protocol);

// The trainer's eval_seed of run `run_seed` (rl::EvaluationSeed).
uint64_t EvaluationSeed(uint64_t run_seed);

// The reset seed of the episode `episode` (0-based, < episodes_per_context) of context
// `context_index` in the set with EpisodeSeed stream `set_stream` (a ContextSetKind's value),
// at the protocol's evaluation: the seed of the episode's last reset.
uint64_t EvaluationEpisodeSeed(const EvaluationProtocol& protocol, uint64_t set_stream,
                               int context_index, int episode);

// Every episode return of a set's contexts, and the set's AER.
struct SetReturns {
  std::vector<envs::Context> contexts;       // [num_contexts], completed
  std::vector<std::vector<double>> returns;  // [num_contexts, episodes_per_context]
  std::vector<double> mean_returns;          // [num_contexts]
  // The mean of mean_returns (results::AverageEpisodicReturn, the AER of one evaluation).
  double aer = 0.0;
  std::string controller;  // the controllers' name()
};

using EnvFactory = std::function<absl::StatusOr<std::unique_ptr<envs::Env>>()>;

// Plays protocol.episodes_per_context undiscounted episodes of each of `contexts` (an env from
// `make_env` per context, SetContext, then Reset with EvaluationEpisodeSeed(protocol,
// set_stream, i, e)) with the controller `make_controller` builds for it, and scores them.
// Errors: ValidateEvaluationProtocol's; InvalidArgument for no contexts; the env's and the
// factories' errors, prefixed with the context.
absl::StatusOr<SetReturns> EvaluateContexts(const EnvFactory& make_env, const std::string& env_name,
                                            const std::vector<envs::Context>& contexts,
                                            uint64_t set_stream, const EvaluationProtocol& protocol,
                                            const ControllerFactory& make_controller);

// EvaluateContexts on the 20 contexts of `env_name`'s set `kind` (envs::MakeContextSet), with
// registered envs (envs::MakeEnv; the env's library must be linked) and the set's stream.
// Errors: those of MakeContextSet (NotFound for an env without context sets) and of
// EvaluateContexts.
absl::StatusOr<SetReturns> EvaluateContextSet(const std::string& env_name,
                                              envs::ContextSetKind kind,
                                              const EvaluationProtocol& protocol,
                                              const ControllerFactory& make_controller);

}  // namespace ctxrl::eval::oracle

#endif  // CTXRL_EVAL_ORACLE_EVALUATION_H_
