// File: rl/run_state_store.h
//
// Where a training run's whole state (rl/run_state.proto) lives between two training steps,
// so that a killed or paused run resumes to the RunResult an uninterrupted one gives, bit for
// bit (rl/trainer.h, TrainerOptions::state_path):
//   - CaptureRunState / RestoreRunState copy the run's pieces (RunStateFields) into a RunState
//     and back;
//   - a RunStateStore holds the run's lock (path + ".lock") while the run lives, writes each
//     state as a checksummed file with the previous one kept at path + ".prev", and loads the
//     newest undamaged one of the same run;
//   - RemoveRunState removes a finished run's files.
//
//   CTXRL_ASSIGN_OR_RETURN(RunStateStore store, RunStateStore::Open(state_path));
//   CTXRL_ASSIGN_OR_RETURN(std::optional<StoredRunState> stored, store.LoadNewest(key));
//   if (stored.has_value()) CTXRL_RETURN_IF_ERROR(RestoreRunState(stored->state, fields));
//   ...
//   CTXRL_ASSIGN_OR_RETURN(RunState state, CaptureRunState(fields, next_step, result));
//   CTXRL_RETURN_IF_ERROR(store.Save(state).status());
#ifndef CTXRL_RL_RUN_STATE_STORE_H_
#define CTXRL_RL_RUN_STATE_STORE_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "base/file_lock.h"
#include "base/rng.h"
#include "results/results.pb.h"
#include "rl/acting_env.h"
#include "rl/agent.h"
#include "rl/replay_buffer.h"
#include "rl/run_state.pb.h"

namespace ctxrl::rl {

// Identifies the run whose state a file holds: "<env> / <method> / seed <N>", a newline, then
// the result's whole config_text.
std::string RunKey(const results::RunResult& result);

// What of a config_text makes a run: two texts with equal keys are configs of the same run.
using ConfigKey = std::function<std::string(absl::string_view config_text)>;

// A RunConfig text (rl/trainer_config.h's TrainerConfigText, or contextual's) without its
// top-level `execution { ... }` block: the execution fields never change the numbers
// (docs/protocol.md, "Seeding").
std::string WithoutExecutionBlock(absl::string_view config_text);

// The pieces of a run that its RunState holds, owned by the trainer. All non-null.
struct RunStateFields {
  Agent* agent = nullptr;
  MultiContextReplayBuffer* replay = nullptr;
  // The training env, its windows and episode-start flags.
  ActingEnv* train = nullptr;
  // Evaluator::mutable_episodes_started(): one count per evaluated set.
  std::vector<int64_t>* evaluation_episodes_started = nullptr;
  // The replay sampler's and the random phase's streams.
  Rng* sampler = nullptr;
  Rng* random_actions = nullptr;
  // [num_envs]: the running return of each training instance's episode.
  std::vector<double>* episode_returns = nullptr;
  // The learning-curve accumulator since the last evaluation.
  double* curve_sum = nullptr;
  int64_t* curve_count = nullptr;
};

// The run's state before training step `next_step` (the evaluation due at it, if any, done and
// in `result`), keyed RunKey(result). The agent's SaveState errors.
absl::StatusOr<RunState> CaptureRunState(const RunStateFields& fields, int64_t next_step,
                                         const results::RunResult& result);

// Sets `fields` from `state`: the agent, the replay buffer, the training env and its windows,
// then the rest. Their errors (DataLoss, FailedPrecondition, InvalidArgument for other sizes),
// and InvalidArgument when the state's episode flags, running returns or evaluation envs do
// not number the run's; on error the pieces before the failing one are already set.
absl::Status RestoreRunState(const RunState& state, const RunStateFields& fields);

// A state as loaded, and the file it came from (`path` or its ".prev").
struct StoredRunState {
  RunState state;
  std::string path;
};

class RunStateStore {
 public:
  // Takes `path` + ".lock" for as long as the store lives, and removes the temporaries that a
  // killed write of `path` left. FailedPrecondition naming `path` while another process holds
  // the lock; errno-based errors naming the lock file. REQUIRES: path's directory exists.
  static absl::StatusOr<RunStateStore> Open(const std::string& path);

  const std::string& path() const { return path_; }

  // Writes `state` atomically to path(), the one there before moved to ".prev" first (a kill
  // between the two leaves only ".prev", which LoadNewest falls back to). Returns the bytes
  // written. InternalError when it does not serialise or the move fails; the write's errors
  // (base/checksummed_file.h) naming the file.
  absl::StatusOr<size_t> Save(const RunState& state);

  // The state in path(), or else in ".prev", of the run `run_key`; nullopt when neither exists.
  // A damaged file (torn, corrupted, not a run state) is reported on stderr, removed (so that
  // the next Save does not rotate it over a good ".prev") and passed over. The saved key is
  // this run's when its first line is run_key's and `config_key` maps the configs after it to
  // the same key. FailedPrecondition naming the file when it holds another run's state; read
  // errors other than DataLoss.
  absl::StatusOr<std::optional<StoredRunState>> LoadNewest(const std::string& run_key,
                                                           const ConfigKey& config_key);

 private:
  RunStateStore(std::string path, FileLock lock) : path_(std::move(path)), lock_(std::move(lock)) {}

  std::string path_;
  FileLock lock_;
};

// Removes a finished run's state files (state_path, its ".prev", ".lock" and temporaries
// that a killed write left). Call it once the RunResult is safely stored. Errors from errno,
// naming the file.
absl::Status RemoveRunState(const std::string& state_path);

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_RUN_STATE_STORE_H_
