// File: tests/mujoco_learning.h
//
// The CI-sized runs of the learning tests on the later release's MuJoCo envs (reacher_easy,
// cheetah_run; docs/environments.md): a method trained by rl::Train on one env under a few
// training contexts, with Table 3's SAC unless the budget says otherwise, evaluated on those
// contexts (or, with num_train_envs, on the env's 20 training contexts) with the deterministic
// policy and scored as the protocol scores a run, the better AER of its last two evaluations;
// and the baseline every such test is measured against, the AER of uniformly random actions.
// The budgets and the scores they gave: docs/learning_tests.md.
#ifndef CTXRL_TESTS_MUJOCO_LEARNING_H_
#define CTXRL_TESTS_MUJOCO_LEARNING_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "envs/env.h"
#include "results/results.pb.h"

namespace ctxrl::testing {

struct MujocoBudget {
  // Training contexts: these, or (empty) the first num_train_envs evenly spaced instances of
  // the env's training set (rl::TrainerOptions), evaluated then on all 20 of them.
  std::vector<envs::Context> train_contexts;
  int num_train_envs = 1;
  int learning_starts = 1000;  // vector steps of uniformly random actions
  int total_steps = 20000;     // training vector steps, one update each
  // Transitions per context in a batch: batch = contexts x batch_per_context.
  int batch_per_context = 256;
  int eval_every = 5000;  // capped at total_steps
  int eval_episodes = 10;
  // Hidden width of the actor and critics (two layers each); 0 keeps Table 3's 256.
  int network_width = 0;
  // The reference code's critic and temperature learning rates (1e-3) instead of Table 3's
  // 3e-4; the actor keeps 3e-4 either way.
  bool reference_learning_rates = false;
  int seed = 0;
};

// The contexts a run with `budget` is evaluated on ("train"): budget.train_contexts, or the env's
// 20 training contexts. envs::MakeContextSet's errors.
absl::StatusOr<std::vector<envs::Context>> EvaluationContexts(const std::string& env,
                                                              const MujocoBudget& budget);

// Trains `method` (a registry name, with its preset) on `env` with `budget`, evaluating the
// training set only; prints the result table and returns the run. The registry's, the method's
// and rl::Train's errors.
absl::StatusOr<results::RunResult> TrainOnMujoco(const std::string& env, const std::string& method,
                                                 const MujocoBudget& budget);

// The run's score on its training set: the better AER of its last two evaluations.
double TrainScore(const results::RunResult& run);

// The training-set AER of the run's evaluation at step 0 (the untrained policy).
double InitialTrainAer(const results::RunResult& run);

// The training-set score (as TrainScore) over the contexts whose `name` parameter equals
// `value` only (e.g. action_factor -1). 0 if there are none.
double TrainScoreWhere(const results::RunResult& run, const std::string& name, double value);

// The AER of uniformly random actions on `env`: `episodes` episodes in each of `contexts`
// (seeds 0, 1, ... per context, actions from Rng(seed, 1)), the mean over episodes, then over
// contexts. The env's errors.
absl::StatusOr<double> RandomPolicyAer(const std::string& env,
                                       const std::vector<envs::Context>& contexts, int episodes);

}  // namespace ctxrl::testing

#endif  // CTXRL_TESTS_MUJOCO_LEARNING_H_
