// File: rl/trainer.h
//
// The training loop of the paper's zero-shot protocol (docs/protocol.md): SAC, conditioned by a
// context method, on a vector env with one instance per training context, then deterministic
// evaluation on the three context sets.
//
//   learning_starts vector steps of uniformly random actions (all instances step together);
//   then for step = 0 .. total_steps:
//     every eval_every steps (and at step 0 and total_steps): evaluate
//     act (stochastic policy) in every instance, store the transitions, one SAC update on a
//     batch of batch_per_context transitions from each context.
// An evaluation runs eval_episodes episodes per context of each set (train, eval_in,
// eval_out) with the deterministic policy, side by side (eval_episodes copies of each
// context, each seeded as that context's episodes one after another would be), and records
// every episode's return.
//
// Every env instance the policy acts in — training or evaluation — is given its true context
// (the replay batch and the acting inputs carry it), which context-aware methods read.
// Methods with a context window K > 0 act on the K transitions before the current step of
// each instance; at every episode start that window is padding, or, with context_warm_up, a
// K-step rollout in the same context followed by a reset (docs/protocol.md). The warm-up is
// the stored prefix of the episode's first transition in the replay buffer.
//
// Transitions are stored with the env's discount (0 terminal, 1 truncated or mid-episode),
// or 0 on truncation too when schedule.terminal_on_truncation is set (the reference's choice).
//
// Seeding: the training VectorEnv uses the run seed (its instance seeds are EpisodeSeed's);
// the evaluation envs use a seed derived from it, so evaluation episodes never replay training
// episodes; the learner, the random-action stream and the replay sampler get their own
// streams. The same options give the same RunResult (except wall_time_seconds).
//
// The loop is this file's; its parts have their own: rl/acting_env.h (the act / step /
// push-window loop and the warm-up), rl/evaluator.h (the evaluation), rl/run_state_store.h (the
// state a run resumes from) and results/run_printing.h (the table and the progress summary).
#ifndef CTXRL_RL_TRAINER_H_
#define CTXRL_RL_TRAINER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "envs/context_sets.h"
#include "envs/env.h"
#include "results/results.pb.h"
#include "results/run_printing.h"
#include "rl/agent.h"
#include "rl/context_method.h"
#include "rl/evaluator.h"
#include "rl/run_state_store.h"
#include "rl/sac_config.pb.h"
#include "rl/trainer_config.pb.h"

namespace ctxrl::rl {

struct TrainerOptions {
  // A registered environment name ("di", "di_friction", "ode", "cartpole", ...); its library
  // must be linked.
  std::string env;
  // What the loop runs; must pass ValidateTrainerConfig (rl/trainer_config.h). The agent's own
  // config is its factory's.
  ScheduleConfig schedule;
  EvaluationConfig evaluation;
  ExecutionConfig execution;
  uint64_t seed = 0;
  // The agent: SAC with `sac` (must pass ValidateSacConfig), conditioned by make_method's
  // context method, built once the env is known (null: DR)...
  SacConfig sac;
  MethodFactory make_method;
  // ... or, when set, the whole agent instead (e.g. the recurrent Amago agent). The RunResult's
  // method is the agent's name().
  AgentFactory make_agent;
  // RunResult.config_text: the run's whole config as text; empty: TrainerConfigText's.
  std::string config_text;
  // What makes a saved run state's config_text this run's: equal keys (the execution fields
  // may differ, they never change the numbers). Null: WithoutExecutionBlock (rl/run_state_store.h),
  // for texts in the RunConfig format; contextual's RunConfigKey reads older formats too.
  ConfigKey config_key;
  // RunResult.method; empty: the agent's name() (a sweep labels variants "DMA*-SH [mask 0.4]").
  std::string method_label;
  // Training contexts. Empty: num_train_envs instances of the env's training set, evenly
  // spaced over its 20 (all 20 by default). Non-empty (e.g. one fixed context): exactly these,
  // num_train_envs is then ignored, and the "train" evaluation uses these contexts.
  std::vector<envs::Context> train_contexts;
  // Evaluate eval_in and eval_out as well as the training contexts.
  bool evaluate_eval_sets = true;
  // A progress line on stderr (steps/s, ETA, last evaluation) and log lines per evaluation.
  bool show_progress = true;
  // Non-empty: the progress is printed in whole lines that start with this label, for runs
  // that share stderr (base/progress.h).
  std::string progress_label;
  // Where the agent is checkpointed (Agent::SaveCheckpoint) after every evaluation, its
  // directory created if missing; empty: never. A run that stops on an error keeps the
  // checkpoint of its last evaluation.
  std::string checkpoint_path;
  // Where the run's whole state (rl/run_state.proto: the agent, the replay buffer, the envs
  // and their windows, every random stream, the result so far) is written after every
  // evaluation, atomically, the previous one kept at state_path + ".prev"; empty: never. The
  // run holds state_path + ".lock" meanwhile: a second process on the same run is refused.
  std::string state_path;
  // With a state at state_path, continue from it: the RunResult is then the one an
  // uninterrupted run gives, bit for bit (wall_time_seconds aside). A damaged state (torn,
  // corrupted, not a state) is passed over for the previous one, and with neither the run
  // starts afresh; a state of another run (env, seed, method or config) is an error.
  bool resume = true;
  // Where the training diagnostics go as CSV (rl/diagnostics_csv.h), every
  // execution.diagnostics_every updates; empty: into the RunResult only.
  std::string diagnostics_path;
  // >= 0: stop with Cancelled right after the state is written at the evaluation of this
  // training step, to be resumed later (schedulers that run jobs in slices; tests).
  int64_t pause_at_step = -1;
};

// Runs the whole schedule (or, with options.resume, the rest of it) and returns the RunResult
// (complete = true). Errors:
// InvalidArgument for a config that fails validation or a replay ring that cannot hold two
// episodes; NotFound for an unknown env (listing the known ones); the method factory's errors;
// env errors; InternalError naming the loss and the
// step when a loss becomes NaN or infinite; the checkpoint's I/O error naming the file. On error,
// `*partial` (if non-null) receives what the run produced so far (complete = false), and the
// checkpoint at options.checkpoint_path (if any) is the one of the last evaluation.
// FailedPrecondition when another process holds the run's state lock or the state belongs to
// another run; Cancelled at options.pause_at_step.
absl::StatusOr<results::RunResult> Train(const TrainerOptions& options,
                                         results::RunResult* partial = nullptr);

// The discount stored for a transition: the env's, or 0 on truncation when
// terminal_on_truncation.
double StoredDiscount(double env_discount, bool truncated, bool terminal_on_truncation);

// The table a run's callers print at its end (results/run_printing.h), under its old name.
using ::ctxrl::results::ResultTable;

// Also declared through this header: EvaluationSeed and ResultContextSet (rl/evaluator.h), and
// RemoveRunState, which removes a finished run's state files (rl/run_state_store.h).

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_TRAINER_H_
