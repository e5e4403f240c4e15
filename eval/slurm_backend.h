// File: eval/slurm_backend.h
//
// Runs a sweep's remaining runs on a Slurm cluster (docs/experiments.md, "On Slurm"): one job
// array per env, one task per run, each task one CPU, the memory a run of that env needs and a
// time limit from the measured cost of its runs, each task the same //rl:train command the
// local backend starts. Tasks resume from their run's state like local runs, so an array cut
// short (a time limit, a lost node, scancel) is re-submitted by running the sweep again: only
// what is incomplete is submitted.
//
// The binary travels: at submission the //rl:train binary and its runfiles (the MuJoCo envs'
// MJCF files, the presets) are copied, symlinks followed, to OUT/slurm/bin/<content hash>/
// (train, train.runfiles/), with the list of the shared libraries it needs (libraries.txt, from
// ldd) and what it was built for (build.txt), and the tasks run that copy: a rebuild after the
// submission changes nothing under queued tasks. A copy of the same content is reused, never
// rewritten. Before any training each task checks its node: the CPU features of the build's
// instruction set and every library of the list; a node that lacks one ends the task with one
// line, "node n3 cannot run this binary: libmujoco.so.2.2.2 not found", and exit code
// kExitNodeCannotRun.
//
// Files, under OUT/slurm/: bin/<hash>/ (the copy), <env>.tasks (one shell-quoted command per
// line, task i on line i + 1) and <env>.sbatch (the array script); task output goes to
// OUT/logs/ as for local runs, plus OUT/logs/slurm-<job>_<task>.log for what Slurm itself and
// the node check say.
#ifndef CTXRL_EVAL_SLURM_BACKEND_H_
#define CTXRL_EVAL_SLURM_BACKEND_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "eval/sweep.h"

namespace ctxrl::eval {

// A task's exit code when its node cannot run the binary (a CPU feature or a library is
// missing, or OUT is not there); //rl:train itself exits 0, 1 or 2.
inline constexpr int kExitNodeCannotRun = 3;

struct SlurmOptions {
  std::string sbatch = "sbatch";  // the sbatch binary
  // Wait for the arrays to end (sbatch --wait, all envs' arrays at once) instead of returning
  // once they are submitted.
  bool wait = false;
  // Extra sbatch arguments, each passed to sbatch as one argument, commas and all:
  // "--partition=cpu", "--exclude=n1,n2", "--account=x". A --time (or -t) among them replaces
  // the limit of TaskTimeLimitMinutes.
  std::vector<std::string> extra_args;
  // At most this many tasks of an array run at once (sbatch --array=0-N%max_concurrent);
  // 0: no throttle.
  int max_concurrent = 0;
  // Work out the copy, scripts, task lists and sbatch commands but write, copy and submit
  // nothing (DryRunText prints them).
  bool dry_run = false;
};

// The //rl:train binary to submit and where its runfiles are: a runfiles manifest ("<runfile>
// <path>" lines, as Bazel writes them) or, when there is none, a runfiles tree; the experiment
// binary's own runfiles (a superset of train's) will do.
struct TrainBinary {
  std::string path;
  std::string runfiles_manifest;
  std::string runfiles_dir;
};

// The memory (MB) a task of `env` is given: the measured peak of a full-budget run's process
// (its replay buffer, the state it saves and loads), with room for the heavier methods.
int TaskMemoryMb(const std::string& env);

// Minutes a run of `method` on `env` took at its env's reference budget (ReferenceTotalSteps:
// 100 000 training steps, 200 000 on ball_in_cup, walker, the reachers and cheetah_run, 500 000
// on walker2d and hopper) on one core of the 2-core AMD EPYC of docs/experiments.md and
// BENCHMARKS.md; where a cell was not measured, the method's DI cost times the env's cost over
// DI's (for the reachers, the cheetah, walker2d and hopper an estimate, not yet measured). An
// unknown method costs as the dearest SAC method, DMA*-SH.
double MeasuredRunMinutes(const std::string& env, const std::string& method);

// The time limit of a task: 3x MeasuredRunMinutes (for slower nodes: the 2.6 GHz Xeon takes
// about twice the EPYC's time, and a node may be shared) plus 30 minutes (start-up, the state
// writes, a resume), times total_steps over the reference budget when the run is longer,
// rounded up to 15 minutes. REQUIRES: total_steps >= 0.
int TaskTimeLimitMinutes(const std::string& env, const std::string& method,
                         int64_t total_steps);

// `minutes` as sbatch --time writes it: "HH:MM:00", or "D-HH:MM:00" from a day on.
std::string SlurmDuration(int minutes);

// Whether `sbatch_args` set a time limit themselves: "--time=T", "--time T", "-t T", "-tT".
bool SetsTimeLimit(const std::vector<std::string>& sbatch_args);

// The instruction set this build targets, from the compiler's predefined macros: the
// experiment binary and the //rl:train beside it come from one Bazel configuration.
struct BuildIsa {
  std::string name;  // "x86-64-v4" (.bazelrc's default), "x86-64-v3" (--config=avx2), ...
  // The /proc/cpuinfo flags a CPU must show to run the build: for x86-64-v4 avx512f avx512bw
  // avx512cd avx512dq avx512vl, for x86-64-v3 avx avx2 bmi1 bmi2 f16c fma movbe; the
  // extensions beyond those of a -march=native build (avx512_vnni, vaes, ...) too.
  std::vector<std::string> cpu_flags;
};
BuildIsa ThisBuildIsa();

// The libraries of `ldd_output`: "<soname> <path>" for each "soname => /path (address)" line,
// in ldd's order (the vDSO and the loader, which name no library file, left out); none for "not
// a dynamic executable". FailedPrecondition quoting the line when a library or a symbol version
// is "not found".
absl::StatusOr<std::vector<std::string>> LibrariesFromLdd(const std::string& ldd_output);

// One job array as submitted (or, in a dry run, as it would be).
struct SubmittedArray {
  std::string env;
  int tasks = 0;
  std::string script_path;  // OUT/slurm/<env>.sbatch
  std::string script;       // its text
  std::string tasks_path;   // OUT/slurm/<env>.tasks
  std::string task_lines;   // its text
  std::vector<std::string> sbatch_command;
  std::string job_id;     // empty when waiting (sbatch prints it at the end) or in a dry run
  bool succeeded = true;  // with wait: every task exited 0
  std::string how;        // with wait, on failure: sbatch's exit status
};

// What SubmitToSlurm did (or, in a dry run, would do).
struct SlurmSubmission {
  std::string source;      // the binary copied
  int runfiles = 0;        // how many runfiles came with it
  std::string binary_dir;  // OUT/slurm/bin/<hash>
  bool reused = false;     // the copy was there already (never in a dry run)
  BuildIsa isa;
  int libraries = 0;  // in the copy's libraries.txt (0 in a dry run)
  std::vector<SubmittedArray> arrays;
};

// The array script of `array` (its env, tasks and tasks_path set), whose tasks run
// `binary_dir`/train: #SBATCH lines for the array (throttled by max_concurrent when > 0), one
// CPU, `memory_mb`, `time_limit` (none when empty), Slurm's log in `log_dir`; then the node
// check (`isa`'s CPU flags, `binary_dir`/libraries.txt through the node's ldd), then the task's
// line of the tasks file. `submitted_as` is recorded in a comment.
std::string ArrayScript(const SubmittedArray& array, const std::string& binary_dir,
                        const BuildIsa& isa, int memory_mb, const std::string& time_limit,
                        int max_concurrent, const std::string& log_dir,
                        const std::string& submitted_as);

// `word` quoted for bash, on one line: as is when it is made of safe characters, in single
// quotes otherwise, or as $'...' when it holds a newline, carriage return or tab.
std::string ShellQuote(const std::string& word);

// Copies `train` (reused when OUT/slurm/bin/<hash> holds it already), writes the tasks and
// scripts of `runs` (grouped by env, in order) under `out`/slurm and submits one array per env;
// with options.dry_run, only reads the binary and its runfiles (for the content hash). Errors:
// NotFound naming a file of the binary or its runfiles that cannot be read; FailedPrecondition
// when ldd says the binary cannot run here; I/O errors naming the file; Unavailable naming
// sbatch and its output when it cannot be started or refuses an array.
absl::StatusOr<SlurmSubmission> SubmitToSlurm(const std::vector<PlannedRun>& runs,
                                              const TrainBinary& train, const std::string& out,
                                              const SlurmOptions& options);

// A dry run's report: what would be copied where, then for each array the sbatch command, the
// script and the tasks file, each under a "==> path <==" line.
std::string DryRunText(const SlurmSubmission& submission);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_SLURM_BACKEND_H_
