// experiment: an experiment grid as one command (docs/experiments.md, "sweeps").
//
//   bazel run //eval:experiment -- --sweep=eval/sweeps/smoke.pbtxt --out=$PWD/smoke [--jobs=2]
//
// Plans the runs of --sweep (eval/sweep.proto; presets in eval/sweeps/), skips those already
// complete in --out, runs the others as //rl:train processes, up to --jobs at a time (each
// pinned to its own core while there are enough), shows one progress line for the whole sweep,
// and ends with the report (//eval:aggregate's tables and figures) in OUT/report. Each run's
// output goes to OUT/logs/<env>__<method>__seed<N>.log. Killed and started again (Ctrl-C,
// kill -9: the runs die with it), a sweep re-runs only what is not complete, and a run in
// progress continues from the state of its last evaluation (//rl:train --resume), with the
// result it would have had uninterrupted. One sweep at a time may
// write a directory (a lock), and a directory holding a run of the same env, method and seed
// under another config is refused unless --allow_mixed. With --backend=slurm the runs go to a
// Slurm cluster instead (eval/slurm_backend.h: a copy of //rl:train that travels, one job array
// per env); --dry_run prints what would be submitted.
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/command_line.h"
#include "base/file_io.h"
#include "base/file_lock.h"
#include "base/progress.h"
#include "base/status_macros.h"
#include "base/text_proto.h"
#include "contextual/run_config.h"
#include "eval/figures.h"
#include "eval/report.h"
#include "eval/run_launcher.h"
#include "eval/slurm_backend.h"
#include "eval/sweep.h"
#include "results/results_io.h"
#include "tools/cpp/runfiles/runfiles.h"

ABSL_FLAG(std::string, sweep, "",
          "the sweep (eval/sweep.proto text), e.g. eval/sweeps/smoke.pbtxt");
ABSL_FLAG(std::string, out, "", "results directory; created if missing");
ABSL_FLAG(int, jobs, 1, "runs at a time (one core each while there are enough cores)");
ABSL_FLAG(bool, allow_mixed, false,
          "keep runs in --out whose config differs from the sweep's (otherwise an error)");
ABSL_FLAG(bool, plots, true, "draw the report's figures (needs python3-matplotlib)");
ABSL_FLAG(std::string, backend, "local",
          "where runs go: local (this machine, --jobs at a time) or slurm (one job array per "
          "env, docs/experiments.md)");
ABSL_FLAG(bool, slurm_wait, false,
          "with --backend=slurm: wait for the arrays to end, then write the report");
ABSL_FLAG(std::string, sbatch, "sbatch", "with --backend=slurm: the sbatch binary");
ABSL_FLAG(std::string, slurm_arg, "",
          "with --backend=slurm: one extra sbatch argument, passed as is (commas too); repeat "
          "it for more, e.g. --slurm_arg=--partition=cpu --slurm_arg=--exclude=n1,n2. A --time "
          "replaces the limit from the runs' measured cost");
ABSL_FLAG(std::vector<std::string>, slurm_args, {},
          "deprecated, use --slurm_arg: extra sbatch arguments, split on every comma (so "
          "--exclude=n1,n2 breaks), e.g. --partition=cpu,--time=04:00:00");
ABSL_FLAG(int, max_concurrent, 0,
          "with --backend=slurm: at most this many tasks of each job array at once (the "
          "array's %N throttle); 0: no throttle");
ABSL_FLAG(bool, dry_run, false,
          "with --backend=slurm: print the sbatch commands, scripts and task lists, then exit "
          "without copying, writing or submitting anything");
ABSL_FLAG(std::string, python, "/usr/bin/python3", "interpreter for the figures");

namespace ctxrl::eval {
namespace {

using Clock = std::chrono::steady_clock;
using RunKey = std::tuple<std::string, std::string, int64_t>;  // env, label, seed

// //rl:train from our runfiles, and where those are: they hold train's own (its data is ours).
absl::StatusOr<TrainBinary> FindTrainBinary(const char* argv0) {
  std::string error;
  std::unique_ptr<bazel::tools::cpp::runfiles::Runfiles> runfiles(
      bazel::tools::cpp::runfiles::Runfiles::Create(argv0, &error));
  if (runfiles == nullptr) {
    return absl::NotFoundError(absl::StrCat("cannot find runfiles for //rl:train: ", error));
  }
  TrainBinary train;
  train.path = runfiles->Rlocation("ctxrl/contextual/train");
  for (const auto& [name, value] : runfiles->EnvVars()) {
    if (name == "RUNFILES_MANIFEST_FILE") train.runfiles_manifest = value;
    if (name == "RUNFILES_DIR") train.runfiles_dir = value;
  }
  return train;
}

// The Slurm options of the flags; `slurm_arg` holds every --slurm_arg given.
SlurmOptions SlurmOptionsFromFlags(const std::vector<std::string>& slurm_arg) {
  SlurmOptions slurm;
  slurm.sbatch = absl::GetFlag(FLAGS_sbatch);
  slurm.wait = absl::GetFlag(FLAGS_slurm_wait);
  slurm.extra_args = absl::GetFlag(FLAGS_slurm_args);
  slurm.extra_args.insert(slurm.extra_args.end(), slurm_arg.begin(), slurm_arg.end());
  slurm.max_concurrent = absl::GetFlag(FLAGS_max_concurrent);
  slurm.dry_run = absl::GetFlag(FLAGS_dry_run);
  return slurm;
}

// The runs still to do: those without a complete result; an existing result of another config
// is an error unless mixing is allowed.
absl::StatusOr<std::vector<PlannedRun>> Remaining(const std::vector<PlannedRun>& planned,
                                                  const std::string& out, int* complete) {
  CTXRL_ASSIGN_OR_RETURN(results::ResultsDir dir, results::ResultsDir::Open(out));
  std::map<RunKey, const results::RunResult*> done;
  for (const results::RunResult& run : dir.runs()) {
    done[{run.env(), run.method(), run.seed()}] = &run;
  }
  std::vector<PlannedRun> remaining;
  *complete = 0;
  for (const PlannedRun& run : planned) {
    auto it = done.find({run.env, run.label, run.seed});
    if (it == done.end()) {
      remaining.push_back(run);
      continue;
    }
    if (contextual::RunConfigKey(it->second->config_text()) !=
            contextual::RunConfigKey(TextProtoString(run.config)) &&
        !absl::GetFlag(FLAGS_allow_mixed)) {
      return absl::FailedPreconditionError(absl::StrCat(
          "'", out, "' holds ", run.env, " / ", run.label, " / seed ", run.seed,
          " run under another config than the sweep's; use another --out, or --allow_mixed to "
          "keep it"));
    }
    ++*complete;
  }
  return remaining;
}

// The report over everything complete in `out`, in OUT/report; then an error if `failed` of
// the `attempted` runs failed.
absl::Status WriteSweepReport(const char* argv0, const std::string& out, int failed,
                              int attempted) {
  CTXRL_ASSIGN_OR_RETURN(results::ResultsDir dir, results::ResultsDir::Open(out));
  const auto failures = [&] {
    return absl::InternalError(absl::StrCat(failed, " of ", attempted,
                                            " runs failed; their logs are in ", out, "/logs"));
  };
  // nothing to report on: what failed is the news, not the empty report
  if (dir.runs().empty() && failed > 0) return failures();
  const std::string report_dir = absl::StrCat(out, "/report");
  CTXRL_RETURN_IF_ERROR(MakeDirectories(report_dir));
  absl::StatusOr<Report> report = BuildReport(dir.runs(), ReportOptions());
  if (!report.ok()) {
    return absl::Status(report.status().code(),
                        absl::StrCat("the report: ", report.status().message()));
  }
  CTXRL_RETURN_IF_ERROR(WriteReport(*report, report_dir));
  if (absl::GetFlag(FLAGS_plots)) {
    CTXRL_RETURN_IF_ERROR(DrawFigures(argv0, report_dir, absl::GetFlag(FLAGS_python)));
  }
  std::fprintf(stderr, "report in %s\n", report_dir.c_str());
  if (failed > 0) return failures();
  return absl::OkStatus();
}

absl::Status Run(const char* argv0, const std::vector<std::string>& slurm_arg) {
  const std::string sweep_path = CommandLinePath(absl::GetFlag(FLAGS_sweep));
  const std::string out = CommandLinePath(absl::GetFlag(FLAGS_out));
  const int jobs = absl::GetFlag(FLAGS_jobs);
  const std::string backend = absl::GetFlag(FLAGS_backend);
  const bool dry_run = absl::GetFlag(FLAGS_dry_run);
  // bad input is refused before anything is written
  if (sweep_path.empty() || out.empty()) {
    return absl::InvalidArgumentError("--sweep and --out are required");
  }
  if (jobs < 1) return absl::InvalidArgumentError(absl::StrCat("--jobs=", jobs, "; expected >= 1"));
  if (backend != "local" && backend != "slurm") {
    return absl::InvalidArgumentError(
        absl::StrCat("--backend=", backend, "; expected local or slurm"));
  }
  if (absl::GetFlag(FLAGS_max_concurrent) < 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--max_concurrent=", absl::GetFlag(FLAGS_max_concurrent), "; expected >= 0"));
  }
  if (dry_run && backend != "slurm") {
    return absl::InvalidArgumentError("--dry_run is for --backend=slurm");
  }
  CTXRL_ASSIGN_OR_RETURN(const std::string text, ReadFile(sweep_path));
  absl::StatusOr<Sweep> sweep = ParseSweep(text);
  if (!sweep.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(sweep_path, ": ", sweep.status().message()));
  }
  CTXRL_ASSIGN_OR_RETURN(const std::vector<PlannedRun> planned, PlanSweep(*sweep));
  CTXRL_ASSIGN_OR_RETURN(const TrainBinary train, FindTrainBinary(argv0));
  int complete = 0;
  if (dry_run) {
    // a look that writes nothing: no directories, no lock; a missing --out holds no run yet
    struct stat info;
    std::vector<PlannedRun> todo = planned;
    if (::stat(out.c_str(), &info) == 0) {
      CTXRL_ASSIGN_OR_RETURN(todo, Remaining(planned, out, &complete));
    }
    std::fprintf(stderr, "%zu runs planned, %d complete in %s, %zu to submit to Slurm\n",
                 planned.size(), complete, out.c_str(), todo.size());
    if (todo.empty()) return absl::OkStatus();
    CTXRL_ASSIGN_OR_RETURN(const SlurmSubmission submission,
                           SubmitToSlurm(todo, train, out, SlurmOptionsFromFlags(slurm_arg)));
    std::fputs(DryRunText(submission).c_str(), stdout);
    return absl::OkStatus();
  }
  CTXRL_RETURN_IF_ERROR(MakeDirectories(absl::StrCat(out, "/logs")));
  CTXRL_ASSIGN_OR_RETURN(
      const FileLock lock,
      FileLock::Acquire(absl::StrCat(out, "/.sweep.lock"),
                        absl::StrCat("the results directory '", out, "' (another sweep)")));
  CTXRL_ASSIGN_OR_RETURN(const std::vector<PlannedRun> todo, Remaining(planned, out, &complete));
  int failed = 0;
  if (backend == "slurm") {
    std::fprintf(stderr, "%zu runs planned, %d complete in %s, %zu to submit to Slurm\n",
                 planned.size(), complete, out.c_str(), todo.size());
    if (todo.empty()) return WriteSweepReport(argv0, out, 0, 0);
    const SlurmOptions slurm = SlurmOptionsFromFlags(slurm_arg);
    CTXRL_ASSIGN_OR_RETURN(const SlurmSubmission submission,
                           SubmitToSlurm(todo, train, out, slurm));
    std::fprintf(stderr,
                 "[slurm] the tasks run %s/train, %s %s (built for %s; a node needs the %d "
                 "libraries of its libraries.txt)\n",
                 submission.binary_dir.c_str(), submission.reused ? "the copy made earlier of"
                                                                   : "a copy of",
                 submission.source.c_str(), submission.isa.name.c_str(), submission.libraries);
    for (const SubmittedArray& array : submission.arrays) {
      std::fprintf(stderr, "[slurm] %s: job array %s, %d tasks%s\n", array.env.c_str(),
                   array.job_id.c_str(), array.tasks,
                   !slurm.wait ? " submitted" : array.succeeded ? " ended" : " had failures");
    }
    if (!slurm.wait) {
      std::fprintf(stderr,
                   "run this command again to submit what is still incomplete (a task resumes "
                   "its run); //eval:aggregate --results=%s --sweep=... reports meanwhile\n",
                   out.c_str());
      return absl::OkStatus();
    }
    // the runs of an array with failures are counted by what they left
    CTXRL_ASSIGN_OR_RETURN(const std::vector<PlannedRun> left, Remaining(planned, out, &complete));
    return WriteSweepReport(argv0, out, static_cast<int>(left.size()),
                            static_cast<int>(todo.size()));
  }
  std::fprintf(stderr, "%zu runs planned, %d complete in %s, %zu to run, %d at a time\n",
               planned.size(), complete, out.c_str(), todo.size(), jobs);

  // up to `jobs` runs at once, each on its own core while there are enough of them
  const int cores = static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN));
  std::map<pid_t, std::pair<const PlannedRun*, int>> running;  // pid -> run, core
  std::set<int> free_cores;
  for (int c = 0; c < cores; ++c) free_cores.insert(c);
  size_t next = 0;
  int finished = 0;
  double run_seconds = 0;
  std::map<pid_t, Clock::time_point> started;
  const auto status_line = [&](const std::string& last) {
    const int left = static_cast<int>(todo.size()) - finished;
    const double mean = finished > 0 ? run_seconds / finished : 0;
    std::fprintf(stderr, "[sweep] %d/%zu complete, %zu running, %d failed, ETA %s  %s\n",
                 complete + finished - failed, planned.size(), running.size(), failed,
                 mean > 0 ? FormatDuration(mean * left / jobs).c_str() : "?", last.c_str());
  };
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < jobs) {
      const PlannedRun& run = todo[next++];
      int core = -1;
      if (jobs <= cores && !free_cores.empty()) {
        core = *free_cores.begin();
        free_cores.erase(free_cores.begin());
      }
      const std::string log = absl::StrCat(
          out, "/logs/", results::RunFileStem(run.env, run.label, run.seed), ".log");
      CTXRL_ASSIGN_OR_RETURN(const pid_t pid,
                             StartProcess(TrainCommand(train.path, run, out), log, core));
      running[pid] = {&run, core};
      started[pid] = Clock::now();
      status_line(absl::StrCat("started ", run.env, " / ", run.label, " / seed ", run.seed));
    }
    CTXRL_ASSIGN_OR_RETURN(const Finished done, WaitForAny());
    auto it = running.find(done.pid);
    if (it == running.end()) continue;  // not one of ours
    const PlannedRun& run = *it->second.first;
    if (it->second.second >= 0) free_cores.insert(it->second.second);
    running.erase(it);
    const double seconds =
        std::chrono::duration<double>(Clock::now() - started[done.pid]).count();
    ++finished;
    run_seconds += seconds;
    if (!done.success) ++failed;
    status_line(absl::StrCat(done.success ? "finished " : "FAILED (", done.success ? "" : done.how,
                             done.success ? "" : ") ", run.env, " / ", run.label, " / seed ",
                             run.seed, " in ", FormatDuration(seconds)));
  }

  return WriteSweepReport(argv0, out, failed, static_cast<int>(todo.size()));
}

}  // namespace
}  // namespace ctxrl::eval

int main(int argc, char** argv) {
  return ctxrl::RunMain(argc, argv, "experiment",
                        "trains a sweep's grid of runs (those not yet complete in --out) and "
                        "writes its report; usage: experiment --sweep=FILE --out=DIR [--jobs=2] "
                        "[--backend=slurm [--slurm_arg=ARG]... [--max_concurrent=N] [--dry_run]]",
                        [argc, argv] {
                          // absl keeps a repeated flag's last value only
                          std::vector<std::string> slurm_arg =
                              ctxrl::RepeatedFlagValues(argc, argv, "slurm_arg");
                          if (slurm_arg.empty() && !absl::GetFlag(FLAGS_slurm_arg).empty()) {
                            slurm_arg = {absl::GetFlag(FLAGS_slurm_arg)};  // a --flagfile's
                          }
                          return ctxrl::eval::Run(argv[0], slurm_arg);
                        });
}
