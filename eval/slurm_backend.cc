#include "eval/slurm_backend.h"

#include <map>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/str_split.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "eval/run_launcher.h"
#include "results/results_io.h"

namespace ctxrl::eval {
namespace {

// The last non-empty line of `text`, trimmed.
std::string LastLine(const std::string& text) {
  std::string last;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    const absl::string_view trimmed = absl::StripAsciiWhitespace(line);
    if (!trimmed.empty()) last = std::string(trimmed);
  }
  return last;
}

}  // namespace

int TaskMemoryMb(const std::string& env) {
  // Peaks measured with a full replay buffer (1 000 000 transitions) while the run saves and
  // reloads its state (docs/experiments.md): DI 190 MB with DR and 383 MB with DMA*-SH,
  // walker 775 MB with DR. The state costs about 3.4 times the buffer (the buffer, its
  // serialised copy and the file's bytes); the buffers of cartpole and ball_in_cup lie
  // between DI's and walker's.
  static const std::map<std::string, int> kMemoryMb = {
      {"di", 1024},       {"di_friction", 1024}, {"ode", 1024},
      {"cartpole", 1536}, {"ball_in_cup", 1536}, {"walker", 2048}};
  auto it = kMemoryMb.find(env);
  return it != kMemoryMb.end() ? it->second : 2048;
}

std::string ShellQuote(const std::string& word) {
  const bool safe = !word.empty() && word.find_first_not_of(
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                         "0123456789_-+=/.,:@%") == std::string::npos;
  if (safe) return word;
  if (word.find_first_of("\n\r\t") != std::string::npos) {
    // bash's $'...' keeps the quoted word on one line (a task is one line of the tasks file)
    return absl::StrCat("$'",
                        absl::StrReplaceAll(word, {{"\\", "\\\\"},
                                                   {"'", "\\'"},
                                                   {"\n", "\\n"},
                                                   {"\r", "\\r"},
                                                   {"\t", "\\t"}}),
                        "'");
  }
  return absl::StrCat("'", absl::StrReplaceAll(word, {{"'", "'\\''"}}), "'");
}

std::string ArrayScript(const std::string& env, const std::string& tasks_file, int num_tasks,
                        int memory_mb, const std::string& log_dir) {
  return absl::StrFormat(
      "#!/bin/bash\n"
      "#SBATCH --job-name=ctxrl-%s\n"
      "#SBATCH --array=0-%d\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task=1\n"
      "#SBATCH --mem=%dM\n"
      "#SBATCH --output=%s/slurm-%%A_%%a.log\n"
      "# One run of a ctxrl sweep per task: line TASK + 1 of the tasks file (a //rl:train\n"
      "# command that resumes from the run's state if it has one).\n"
      "set -euo pipefail\n"
      "command=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" %s)\n"
      "eval \"exec ${command}\"\n",
      env, num_tasks - 1, memory_mb, log_dir, ShellQuote(tasks_file));
}

absl::StatusOr<std::vector<SubmittedArray>> SubmitToSlurm(const std::vector<PlannedRun>& runs,
                                                          const std::string& train_binary,
                                                          const std::string& out,
                                                          const SlurmOptions& options) {
  const std::string slurm_dir = absl::StrCat(out, "/slurm");
  const std::string log_dir = absl::StrCat(out, "/logs");
  CTXRL_RETURN_IF_ERROR(MakeDirectories(slurm_dir));
  CTXRL_RETURN_IF_ERROR(MakeDirectories(log_dir));
  // env -> its runs' commands, envs in the sweep's order
  std::vector<std::string> envs;
  std::map<std::string, std::vector<std::string>> commands;
  for (const PlannedRun& run : runs) {
    if (!commands.count(run.env)) envs.push_back(run.env);
    std::vector<std::string> words;
    for (const std::string& word : TrainCommand(train_binary, run, out)) {
      words.push_back(ShellQuote(word));
    }
    // each task's output also goes to the run's own log, as with the local backend
    words.push_back(absl::StrCat(
        ">> ", ShellQuote(absl::StrCat(log_dir, "/",
                                       results::RunFileStem(run.env, run.label, run.seed),
                                       ".log")),
        " 2>&1"));
    commands[run.env].push_back(absl::StrJoin(words, " "));
  }

  std::vector<SubmittedArray> arrays;
  std::map<pid_t, size_t> submitting;  // sbatch pid -> array
  for (const std::string& env : envs) {
    const std::vector<std::string>& lines = commands[env];
    const std::string tasks = absl::StrCat(slurm_dir, "/", env, ".tasks");
    const std::string script = absl::StrCat(slurm_dir, "/", env, ".sbatch");
    CTXRL_RETURN_IF_ERROR(
        WriteFileAtomically(tasks, absl::StrCat(absl::StrJoin(lines, "\n"), "\n")));
    CTXRL_RETURN_IF_ERROR(WriteFileAtomically(
        script, ArrayScript(env, tasks, static_cast<int>(lines.size()), TaskMemoryMb(env),
                            log_dir)));
    std::vector<std::string> command = {options.sbatch, "--parsable"};
    if (options.wait) command.push_back("--wait");
    command.insert(command.end(), options.extra_args.begin(), options.extra_args.end());
    command.push_back(script);
    const std::string submit_log = absl::StrCat(slurm_dir, "/", env, ".sbatch.out");
    CTXRL_RETURN_IF_ERROR(WriteFileAtomically(submit_log, ""));
    absl::StatusOr<pid_t> pid = StartProcess(command, submit_log, /*core=*/-1);
    if (!pid.ok()) {
      return absl::UnavailableError(
          absl::StrCat("cannot start '", options.sbatch, "': ", pid.status().message()));
    }
    SubmittedArray array;
    array.env = env;
    array.tasks = static_cast<int>(lines.size());
    submitting[*pid] = arrays.size();
    arrays.push_back(array);
  }
  // every sbatch at once: with --wait, each returns when its array has ended
  while (!submitting.empty()) {
    CTXRL_ASSIGN_OR_RETURN(const Finished done, WaitForAny());
    auto it = submitting.find(done.pid);
    if (it == submitting.end()) continue;
    SubmittedArray& array = arrays[it->second];
    submitting.erase(it);
    const std::string submit_log = absl::StrCat(slurm_dir, "/", array.env, ".sbatch.out");
    CTXRL_ASSIGN_OR_RETURN(const std::string said, ReadFile(submit_log));
    // --parsable prints "<job id>[;<cluster>]" first; errors follow on the same stream
    const std::string first = std::string(absl::StripAsciiWhitespace(
        said.substr(0, said.find('\n'))));
    const bool has_id = !first.empty() && absl::ascii_isdigit(first[0]);
    array.job_id = has_id ? first.substr(0, first.find(';')) : "";
    if (!done.success) {
      if (!has_id && done.how == "exit 127" && LastLine(said).empty()) {
        return absl::UnavailableError(absl::StrCat(
            "cannot run '", options.sbatch, "' (not found or not executable); install Slurm's "
            "client or pass --sbatch"));
      }
      if (!has_id) {
        return absl::UnavailableError(absl::StrCat("sbatch refused the ", array.env,
                                                   " array (", done.how, "): ", LastLine(said),
                                                   " (script ", slurm_dir, "/", array.env,
                                                   ".sbatch)"));
      }
      array.succeeded = false;  // waited, and some task failed
      array.how = done.how;
    }
  }
  return arrays;
}

}  // namespace ctxrl::eval
