// File: rl/evaluator.h
//
// The trainer's evaluation of a policy on the context sets (docs/protocol.md, "Evaluation"):
// eval_episodes episodes per context of each set (train, and eval_in and eval_out unless
// turned off) with the deterministic policy, every episode's return recorded, and the
// method's inferred context z sampled along each context's first episode.
//
// A set's episodes run side by side: its VectorEnv holds `copies` = EvaluationConfig.side_by_side
// (0: 1 for MuJoCo envs, eval_episodes for DI / ODE) copies of its contexts, and in round r,
// instance j = c·num_contexts + i plays context i's episode e = r·copies + c. Each episode is
// seeded as if each context ran its episodes one after another (one instance per context, e
// counting its resets, warm-up resets included, over all evaluations of the run), so the
// returns do not depend on `copies` beyond rounding; a last round's copies past
// eval_episodes run too, but their returns are dropped.
//
//   CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<Evaluator> evaluator,
//                          Evaluator::Create(options, agent.get()));
//   CTXRL_RETURN_IF_ERROR(evaluator->Evaluate(step, result));  // appends an Evaluation
#ifndef CTXRL_RL_EVALUATOR_H_
#define CTXRL_RL_EVALUATOR_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "envs/context_sets.h"
#include "envs/env.h"
#include "envs/vector_env.h"
#include "results/results.pb.h"
#include "rl/acting_env.h"
#include "rl/agent.h"
#include "rl/trainer_config.pb.h"

namespace ctxrl::rl {

// The seed of run `run_seed`'s evaluation episodes: each reset of an evaluation env is seeded
// envs::EpisodeSeed(EvaluationSeed(run_seed), set, context, reset count) (docs/protocol.md,
// "Seeding"), so that no evaluation episode replays a training one; eval/oracle replays the
// same episodes with it.
uint64_t EvaluationSeed(uint64_t run_seed);

// A context set's name in results (train, eval_in, eval_out).
results::ContextSet ResultContextSet(envs::ContextSetKind kind);

struct EvaluatorOptions {
  // A registered environment name; its library must be linked.
  std::string env;
  // Reads eval_episodes, eval_side_by_side, representation_stride and context_warm_up.
  ScheduleConfig schedule;  // context_warm_up
  EvaluationConfig evaluation;
  // The run's seed; the envs are seeded EvaluationSeed(run_seed).
  uint64_t run_seed = 0;
  // The "train" set's contexts; empty: the env's 20 training contexts.
  std::vector<envs::Context> train_contexts;
  // Evaluate eval_in and eval_out (20 contexts each) as well.
  bool evaluate_eval_sets = true;
  // The env's explicit context (envs::ContextRanges; empty for an env without one): the
  // acting inputs' true contexts and the representation samples' context values.
  std::vector<envs::ContextRange> context_ranges;
  envs::VectorEnvOptions env_options;
};

class Evaluator {
 public:
  // The evaluation envs of every set, in result order (train, eval_in, eval_out), acted in by
  // `agent`. Errors: envs::MakeContextSet's and envs::VectorEnv::Create's (NotFound for an
  // unknown env, InvalidArgument for a context out of range). REQUIRES: agent non-null and
  // outliving the evaluator.
  static absl::StatusOr<std::unique_ptr<Evaluator>> Create(const EvaluatorOptions& options,
                                                           Agent* agent);

  // Appends to `result` an Evaluation at training step `step` (a SetEvaluation per set: each
  // context's values and eval_episodes returns) and, with representation_stride > 0 and an
  // agent that infers z, one RepresentationSamples per set (z every stride steps of each
  // context's first episode, with the context's index and values). The env's errors; on error
  // `result` keeps what the evaluation had recorded.
  absl::Status Evaluate(int64_t step, results::RunResult& result);

  // Resets so far of one context of each set (all its contexts reset alike), in result order:
  // part of the run's state (rl/run_state_store.h), since each episode's seed counts them.
  std::vector<int64_t>* mutable_episodes_started() { return &episodes_started_; }

 private:
  // A set's evaluation env: `copies` copies of its num_contexts contexts.
  struct EvalEnv {
    results::ContextSet set = results::CONTEXT_SET_UNSPECIFIED;
    ActingEnv acting;
    int num_contexts = 0;
    uint64_t stream = 0;  // the set's EpisodeSeed stream
  };

  Evaluator(const EvaluatorOptions& options, Agent* agent);
  // The evaluation env of `set`: EvalSideBySide() copies of each of `contexts`.
  absl::StatusOr<EvalEnv> MakeEvalEnv(results::ContextSet set,
                                      const std::vector<envs::Context>& contexts,
                                      uint64_t stream) const;
  // EvaluationConfig.side_by_side, 0 resolved for the env.
  int EvalSideBySide() const;
  // Resets per episode: 2 with a warm-up rollout, else 1.
  int ResetsPerEpisode() const;
  // Appends the agent's z of the first `rows` instances of `acting` (if it infers one) to
  // `samples`, with each instance's index and true context.
  void RecordRepresentation(const ActingEnv& acting, int rows,
                            results::RepresentationSamples& samples);

  EvaluatorOptions options_;
  Agent* agent_;
  ActingLoop loop_;
  uint64_t eval_seed_;
  std::vector<EvalEnv> sets_;
  std::vector<int64_t> episodes_started_;  // [sets_.size()]
};

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_EVALUATOR_H_
