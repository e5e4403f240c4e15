// File: eval/run_launcher.h
//
// Starts one planned run (eval/sweep.h) as a //rl:train process writing into a results
// directory, optionally pinned to one core, its output in a log file, and waits for it.
// Processes keep runs apart: a crashing or killed run takes nothing else with it.
#ifndef CTXRL_EVAL_RUN_LAUNCHER_H_
#define CTXRL_EVAL_RUN_LAUNCHER_H_

#include <sys/types.h>

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "eval/sweep.h"

namespace ctxrl::eval {

// The command line of `run`: `train_binary` --env --method --seed --label --out=results_dir
// --config (the run's overrides as text) --progress=false.
std::vector<std::string> TrainCommand(const std::string& train_binary, const PlannedRun& run,
                                      const std::string& results_dir);

// Starts `command` with stdout and stderr appended to `log_path`, pinned to `core` if >= 0.
// The child is killed when the calling process dies, however it dies.
// Returns the child's pid; the errno of a failed fork or open, naming what failed.
absl::StatusOr<pid_t> StartProcess(const std::vector<std::string>& command,
                                   const std::string& log_path, int core);

// Waits for any child started by StartProcess: its pid and whether it exited with status 0.
// FailedPrecondition if there is none.
struct Finished {
  pid_t pid = -1;
  bool success = false;
  std::string how;  // "exit 1", "signal 9"
};
absl::StatusOr<Finished> WaitForAny();

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_RUN_LAUNCHER_H_
