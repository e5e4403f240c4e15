// File: eval/slurm_backend.h
//
// Runs a sweep's remaining runs on a Slurm cluster (docs/experiments.md, "On Slurm"): one job
// array per env, one task per run, each task one CPU and the memory a run of that env needs,
// each task the same //rl:train command the local backend starts. Tasks resume from their
// run's state like local runs, so an array cut short (a time limit, a lost node, scancel) is
// re-submitted by running the sweep again: only what is incomplete is submitted.
//
// Files, under OUT/slurm/: <env>.tasks (one shell-quoted command per line, task i on line
// i + 1) and <env>.sbatch (the array script); task output goes to OUT/logs/ as for local runs,
// plus OUT/logs/slurm-<job>_<task>.log for what Slurm itself says.
#ifndef CTXRL_EVAL_SLURM_BACKEND_H_
#define CTXRL_EVAL_SLURM_BACKEND_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "eval/sweep.h"

namespace ctxrl::eval {

struct SlurmOptions {
  std::string sbatch = "sbatch";  // the sbatch binary
  // Wait for the arrays to end (sbatch --wait, all envs' arrays at once) instead of returning
  // once they are submitted.
  bool wait = false;
  // Extra sbatch arguments, e.g. "--partition=cpu", "--time=04:00:00", "--account=x".
  std::vector<std::string> extra_args;
};

// The memory (MB) a task of `env` is given: the measured peak of a full-budget run's process
// (its replay buffer, the state it saves and loads), with room for the heavier methods.
int TaskMemoryMb(const std::string& env);

// `word` quoted for bash, on one line: as is when it is made of safe characters, in single
// quotes otherwise, or as $'...' when it holds a newline, carriage return or tab.
std::string ShellQuote(const std::string& word);

// The array script for `num_tasks` tasks reading their commands from `tasks_file`.
std::string ArrayScript(const std::string& env, const std::string& tasks_file, int num_tasks,
                        int memory_mb, const std::string& log_dir);

// A submitted array: its env, job id (empty when waiting: sbatch prints it at the end) and
// tasks.
struct SubmittedArray {
  std::string env;
  std::string job_id;
  int tasks = 0;
  bool succeeded = true;  // with wait: every task exited 0
  std::string how;        // with wait, on failure: sbatch's exit status
};

// Writes the tasks and scripts of `runs` (grouped by env, in order) under `out`/slurm and
// submits one array per env. Errors: I/O errors naming the file; Unavailable naming sbatch and
// its output when it cannot be started or refuses the array.
absl::StatusOr<std::vector<SubmittedArray>> SubmitToSlurm(const std::vector<PlannedRun>& runs,
                                                          const std::string& train_binary,
                                                          const std::string& out,
                                                          const SlurmOptions& options);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_SLURM_BACKEND_H_
