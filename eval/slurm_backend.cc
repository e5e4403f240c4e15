#include "eval/slurm_backend.h"

#include <dirent.h>
#include <ftw.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/str_split.h"
#include "base/check.h"
#include "base/checksummed_file.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "envs/context_sets.h"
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

// One file of the binary's copy.
struct CopiedFile {
  std::string relative;  // "train", "train.runfiles/<runfile>"
  std::string source;
  bool executable = false;
  std::string contents;
};

absl::Status ReadTree(const std::string& dir, const std::string& relative, int depth,
                      std::vector<CopiedFile>* files);

// Reads `source` (symlinks followed) as `relative`, or the tree under it if it is a directory.
absl::Status ReadSource(const std::string& source, const std::string& relative, int depth,
                        std::vector<CopiedFile>* files) {
  struct stat info;
  if (::stat(source.c_str(), &info) != 0) {
    return absl::NotFoundError(absl::StrCat("cannot read '", source, "' (", relative,
                                            " of the binary to submit): ", std::strerror(errno)));
  }
  if (S_ISDIR(info.st_mode)) return ReadTree(source, relative, depth + 1, files);
  CopiedFile file;
  file.relative = relative;
  file.source = source;
  file.executable = (info.st_mode & 0111) != 0;
  absl::StatusOr<std::string> contents = ReadFile(source);
  if (!contents.ok()) {
    return absl::NotFoundError(absl::StrCat("cannot read '", source, "' (", relative,
                                            " of the binary to submit): ",
                                            contents.status().message()));
  }
  file.contents = *std::move(contents);
  files->push_back(std::move(file));
  return absl::OkStatus();
}

absl::Status ReadTree(const std::string& dir, const std::string& relative, int depth,
                      std::vector<CopiedFile>* files) {
  // a runfiles tree is a few levels deep; this deep, a symlink loops
  if (depth > 40) {
    return absl::FailedPreconditionError(absl::StrCat("'", dir, "' nests too deep (a loop?)"));
  }
  DIR* handle = ::opendir(dir.c_str());
  if (handle == nullptr) {
    return absl::NotFoundError(
        absl::StrCat("cannot list '", dir, "' (runfiles to submit): ", std::strerror(errno)));
  }
  std::vector<std::string> names;
  while (const dirent* entry = ::readdir(handle)) {
    const std::string name = entry->d_name;
    if (name != "." && name != "..") names.push_back(name);
  }
  ::closedir(handle);
  for (const std::string& name : names) {
    // the tree's own manifest names the files where Bazel keeps them, not in the copy; a
    // manifest there would make the runfiles library read those instead
    if (depth == 0 && name == "MANIFEST") continue;
    CTXRL_RETURN_IF_ERROR(
        ReadSource(absl::StrCat(dir, "/", name), absl::StrCat(relative, "/", name), depth, files));
  }
  return absl::OkStatus();
}

// The binary and its runfiles, sorted by their place in the copy.
absl::StatusOr<std::vector<CopiedFile>> ReadBinary(const TrainBinary& train) {
  std::vector<CopiedFile> files;
  CTXRL_RETURN_IF_ERROR(ReadSource(train.path, "train", 0, &files));
  files.front().executable = true;
  if (!train.runfiles_manifest.empty()) {
    CTXRL_ASSIGN_OR_RETURN(const std::string manifest, ReadFile(train.runfiles_manifest));
    for (absl::string_view line : absl::StrSplit(manifest, '\n', absl::SkipEmpty())) {
      // "<runfile> <path>"; an empty file has no path
      const size_t space = line.find(' ');
      const std::string runfile(line.substr(0, space));
      const std::string target(space == absl::string_view::npos ? "" : line.substr(space + 1));
      const std::string relative = absl::StrCat("train.runfiles/", runfile);
      if (target.empty()) {
        files.push_back({relative, "", false, ""});
      } else {
        CTXRL_RETURN_IF_ERROR(ReadSource(target, relative, 0, &files));
      }
    }
  } else if (!train.runfiles_dir.empty()) {
    CTXRL_RETURN_IF_ERROR(ReadTree(train.runfiles_dir, "train.runfiles", 0, &files));
  }
  std::sort(files.begin(), files.end(),
            [](const CopiedFile& a, const CopiedFile& b) { return a.relative < b.relative; });
  return files;
}

// 16 hex digits that change with any file's place, mode or bytes.
std::string ContentHash(const std::vector<CopiedFile>& files) {
  std::string index;
  for (const CopiedFile& file : files) {
    absl::StrAppendFormat(&index, "%s%c%d%c%016x\n", file.relative, '\0', file.executable, '\0',
                          Fnv1a64(file.contents));
  }
  return absl::StrFormat("%016x", Fnv1a64(index));
}

int RemoveEntry(const char* path, const struct stat*, int, struct FTW*) { return ::remove(path); }

// rm -rf, for a copy left unfinished.
void RemoveTree(const std::string& dir) {
  ::nftw(dir.c_str(), RemoveEntry, 16, FTW_DEPTH | FTW_PHYS);
}

// `command`'s output (stdout and stderr) and how it ended.
absl::StatusOr<std::pair<std::string, Finished>> Capture(const std::vector<std::string>& command,
                                                         const std::string& output_path) {
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(output_path, ""));
  CTXRL_ASSIGN_OR_RETURN(const pid_t pid, StartProcess(command, output_path, /*core=*/-1));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return absl::ErrnoToStatus(errno, absl::StrCat("waiting for ", command[0]));
  }
  Finished finished;
  finished.pid = pid;
  finished.success = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  finished.how = WIFEXITED(status) ? absl::StrCat("exit ", WEXITSTATUS(status))
                                   : absl::StrCat("signal ", WTERMSIG(status));
  CTXRL_ASSIGN_OR_RETURN(std::string output, ReadFile(output_path));
  ::unlink(output_path.c_str());
  return std::make_pair(std::move(output), finished);
}

// Writes `files` to `binary_dir` with libraries.txt and build.txt, unless it is there already
// (a directory appears whole: it is written under a temporary name, then renamed). Returns
// whether it was there and how many libraries the list holds.
absl::StatusOr<std::pair<bool, int>> MakeCopy(const std::vector<CopiedFile>& files,
                                              const std::string& binary_dir,
                                              const BuildIsa& isa) {
  struct stat info;
  const std::string libraries_path = absl::StrCat(binary_dir, "/libraries.txt");
  if (::stat(libraries_path.c_str(), &info) == 0) {
    CTXRL_ASSIGN_OR_RETURN(const std::string list, ReadFile(libraries_path));
    const std::vector<absl::string_view> lines = absl::StrSplit(list, '\n', absl::SkipEmpty());
    return std::make_pair(true, static_cast<int>(lines.size()));
  }
  const std::string temp = absl::StrCat(binary_dir, ".tmp.", ::getpid());
  RemoveTree(temp);
  const auto fail = [&temp](absl::Status status) {
    RemoveTree(temp);
    return status;
  };
  for (const CopiedFile& file : files) {
    const std::string path = absl::StrCat(temp, "/", file.relative);
    absl::Status written = MakeDirectories(path.substr(0, path.rfind('/')));
    if (written.ok()) written = WriteFileAtomically(path, file.contents);
    if (written.ok() && ::chmod(path.c_str(), file.executable ? 0755 : 0644) != 0) {
      written = absl::ErrnoToStatus(errno, absl::StrCat("cannot chmod '", path, "'"));
    }
    if (!written.ok()) return fail(written);
  }
  // the libraries as this machine's loader resolves them
  absl::StatusOr<std::pair<std::string, Finished>> ldd =
      Capture({"ldd", absl::StrCat(temp, "/train")}, absl::StrCat(temp, "/ldd.out"));
  if (!ldd.ok()) return fail(ldd.status());
  const bool is_static = absl::StrContains(ldd->first, "not a dynamic executable");
  if (!ldd->second.success && !is_static) {
    return fail(absl::FailedPreconditionError(
        absl::StrCat("cannot list the libraries of '", files.front().source, "': ldd ",
                     ldd->second.how, ": ", LastLine(ldd->first))));
  }
  absl::StatusOr<std::vector<std::string>> libraries = LibrariesFromLdd(ldd->first);
  if (!libraries.ok()) {
    return fail(absl::FailedPreconditionError(
        absl::StrCat("'", files.front().source, "' cannot run here: ",
                     libraries.status().message())));
  }
  char when[32] = "";
  const std::time_t now = std::time(nullptr);
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const std::string build = absl::StrCat(
      "source ", files.front().source, "\nruns_as ", binary_dir, "/train\nrunfiles ",
      files.size() - 1, "\nisa ", isa.name, "\ncpu_flags ", absl::StrJoin(isa.cpu_flags, " "),
      "\ncopied_at ", when, "\n");
  absl::Status written = WriteFileAtomically(absl::StrCat(temp, "/build.txt"), build);
  if (written.ok()) {
    written = WriteFileAtomically(
        absl::StrCat(temp, "/libraries.txt"),
        libraries->empty() ? "" : absl::StrCat(absl::StrJoin(*libraries, "\n"), "\n"));
  }
  if (!written.ok()) return fail(written);
  if (::rename(temp.c_str(), binary_dir.c_str()) != 0) {
    const int error = errno;
    RemoveTree(temp);
    // another submission made the same copy meanwhile
    if ((error == EEXIST || error == ENOTEMPTY) && ::stat(libraries_path.c_str(), &info) == 0) {
      return std::make_pair(true, static_cast<int>(libraries->size()));
    }
    return absl::ErrnoToStatus(error, absl::StrCat("cannot rename '", temp, "' to '",
                                                   binary_dir, "'"));
  }
  return std::make_pair(false, static_cast<int>(libraries->size()));
}

// The node check of the array script: one line and kExitNodeCannotRun if the node lacks a CPU
// feature of the build or a library of the list.
std::string NodeCheck(const BuildIsa& isa) {
  std::string check = absl::StrFormat(
      "# this node first, before any training: one line and exit %d if it cannot run the binary\n"
      "cannot_run() {\n"
      "  echo \"node ${SLURMD_NODENAME:-$(hostname)} cannot run this binary: $*\" >&2\n"
      "  exit %d\n"
      "}\n"
      "[[ -x \"${bin}/train\" && -r \"${bin}/libraries.txt\" && -r \"${tasks}\" ]] ||\n"
      "  cannot_run \"${bin}/train or ${tasks} is not there (OUT must be on a file system the "
      "nodes share)\"\n",
      kExitNodeCannotRun, kExitNodeCannotRun);
  if (!isa.cpu_flags.empty()) {
    absl::StrAppend(&check, "for flag in ", absl::StrJoin(isa.cpu_flags, " "), "; do\n",
                    "  grep -qw -- \"${flag}\" /proc/cpuinfo ||\n",
                    "    cannot_run \"its CPU lacks ${flag} (built for ", isa.name, ")\"\n",
                    "done\n");
  }
  absl::StrAppend(
      &check,
      "# every library of the list, as this node's loader resolves them (none: a static binary)\n"
      "if [[ -s \"${bin}/libraries.txt\" ]]; then\n"
      "  resolved=$(ldd \"${bin}/train\" 2>&1) ||\n"
      "    cannot_run \"ldd ${bin}/train: $(tail -n 1 <<< \"${resolved}\")\"\n"
      "  while read -r library _; do\n"
      "    awk -v library=\"${library}\" "
      "'$1 == library && $2 == \"=>\" && $3 != \"not\" { ok = 1 } END { exit !ok }' \\\n"
      "      <<< \"${resolved}\" || cannot_run \"${library} not found\"\n"
      "  done < \"${bin}/libraries.txt\"\n"
      "  if grep -q \"not found\" <<< \"${resolved}\"; then\n"
      "    cannot_run \"$(grep -m 1 \"not found\" <<< \"${resolved}\" |\n"
      "      sed 's/^[[:space:]]*//')\"\n"
      "  fi\n"
      "fi\n");
  return check;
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
      {"cartpole", 1536}, {"ball_in_cup", 1536}, {"walker", 2048},
      // not measured: an estimate, as cartpole's (transitions of a similar size: 6 observation
      // and 2 action values against 5 and 1, the same window of 128)
      {"reacher_easy", 1536}, {"reacher_hard", 1536},
      // not measured either: as walker's (17 observation and 6 action values against 24 and 6)
      {"cheetah_run", 2048},
      {"walker2d", 2048},
      // and as walker2d's (11 observation and 3 action values against 17 and 6: on the safe side)
      {"hopper", 2048}};
  auto it = kMemoryMb.find(env);
  return it != kMemoryMb.end() ? it->second : 2048;
}

double MeasuredRunMinutes(const std::string& env, const std::string& method) {
  // A full-budget DI run on one core of the 2-core AMD EPYC (Zen 5), Table 3's budget, the
  // upper end of what was measured: docs/experiments.md (DR and Concat ~12-17 minutes, DMA* 30,
  // DA ~60) and BENCHMARKS.md ("Full-budget runs, seed 0": DMA 13.3, DMA-Pearl 18.7; DMA* 33.7
  // beside CI; DMA*-SH 47-65 on a quiet core and 66 of CPU beside benchmarks; Amago at the
  // paper's size 3.22 updates/s, ~9 hours; amago_reduced 79.5 updates/s, ~30 minutes).
  static const std::map<std::string, double> kDiMinutes = {
      {"dr", 17},          {"concat", 17}, {"dma", 19},   {"dma_pearl", 19},
      {"dma_star", 34},    {"da", 60},     {"dma_star_sh", 66},
      {"amago", 9 * 60},   {"amago_reduced", 30}};
  // Each env's cost over DI's at its reference budget: ODE's runs cost what DI's do (DMA 11.8,
  // DMA* 12.2, DMA*-SH 92.8 beside benchmarks against DI's 91.0), cartpole's too (Concat 10.6,
  // DA 55.8); ball_in_cup and walker train twice the steps on costlier physics (DR 30 and 41
  // minutes, README.md) and get 2.5x and 3x.
  // The reachers are not measured; estimated at 2x: cartpole's cost per step (the same window
  // of 128; one Euler step of a 2-joint arm per control step costs less than cartpole's RK4
  // step, and the physics is a small part of a step either way) for twice the steps. The
  // cheetah is not measured either; estimated as walker (3x): the same 200 000 steps with
  // networks of about walker's size (17 + 6 against 24 + 6 inputs); its physics is one MuJoCo
  // step per control step against walker's 10, which errs on the safe side. Walker2d, not
  // measured: walker's per step (networks of the same size; 4 RK4 steps per control step cost
  // about walker's 10 Euler steps: 83 us per step in mujoco_env_benchmark) for 2.5 times the
  // steps (500 000), so 7.5x. Hopper, not measured: as walker2d (the same budget; its networks
  // are a little smaller, 11 + 3 inputs against 17 + 6, and its physics cheaper, which errs on
  // the safe side).
  static const std::map<std::string, double> kEnvFactor = {
      {"di", 1},           {"di_friction", 1},   {"ode", 1},
      {"cartpole", 1},     {"ball_in_cup", 2.5}, {"walker", 3},
      {"reacher_easy", 2}, {"reacher_hard", 2},  {"cheetah_run", 3},
      {"walker2d", 7.5},   {"hopper", 7.5}};
  auto method_it = kDiMinutes.find(method);
  const double di_minutes = method_it != kDiMinutes.end() ? method_it->second : 66;
  auto env_it = kEnvFactor.find(env);
  double factor = env_it != kEnvFactor.end() ? env_it->second : 3;
  // Amago's backbone reads the last K steps: K = 128 on the MuJoCo envs' (the paper's cartpole
  // value) against DI's 24, 6.2x the update (BENCHMARKS.md: 0.52 against 3.22 updates/s)
  if (absl::StartsWith(method, "amago") && envs::IsMujocoEnv(env)) {
    factor *= 6.2;
  }
  return di_minutes * factor;
}

int TaskTimeLimitMinutes(const std::string& env, const std::string& method,
                         int64_t total_steps) {
  CTXRL_CHECK_GE(total_steps, 0) << "TaskTimeLimitMinutes(" << env << ", " << method << ")";
  const int64_t reference = ReferenceTotalSteps(env);
  const double budget = std::max(1.0, static_cast<double>(total_steps) / reference);
  const double minutes = (3 * MeasuredRunMinutes(env, method) + 30) * budget;
  return static_cast<int>(std::ceil(minutes / 15) * 15);
}

std::string SlurmDuration(int minutes) {
  const int days = minutes / (24 * 60), hours = minutes / 60 % 24, rest = minutes % 60;
  return days > 0 ? absl::StrFormat("%d-%02d:%02d:00", days, hours, rest)
                  : absl::StrFormat("%02d:%02d:00", hours, rest);
}

bool SetsTimeLimit(const std::vector<std::string>& sbatch_args) {
  for (const std::string& arg : sbatch_args) {
    // not --time-min, which is another option
    if (arg == "--time" || absl::StartsWith(arg, "--time=")) return true;
    if (absl::StartsWith(arg, "-t") && !absl::StartsWith(arg, "--")) return true;
  }
  return false;
}

BuildIsa ThisBuildIsa() {
  BuildIsa isa;
#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512CD__) && \
    defined(__AVX512DQ__) && defined(__AVX512VL__)
  isa.name = "x86-64-v4";
  isa.cpu_flags = {"avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl"};
#elif defined(__AVX2__) && defined(__FMA__) && defined(__BMI2__)
  isa.name = "x86-64-v3";
  isa.cpu_flags = {"avx", "avx2", "bmi1", "bmi2", "f16c", "fma", "movbe"};
#elif defined(__SSE4_2__) && defined(__POPCNT__)
  isa.name = "x86-64-v2";
  isa.cpu_flags = {"ssse3", "sse4_1", "sse4_2", "popcnt"};
#elif defined(__x86_64__)
  isa.name = "x86-64";
#else
  isa.name = "not x86-64";
#endif
  // what a -march=native build may use beyond those levels, as /proc/cpuinfo names it
  std::vector<std::string> extensions;
#ifdef __AVX512VNNI__
  extensions.push_back("avx512_vnni");
#endif
#ifdef __AVX512BF16__
  extensions.push_back("avx512_bf16");
#endif
#ifdef __AVX512IFMA__
  extensions.push_back("avx512ifma");
#endif
#ifdef __AVX512VBMI__
  extensions.push_back("avx512vbmi");
#endif
#ifdef __AVX512VBMI2__
  extensions.push_back("avx512_vbmi2");
#endif
#ifdef __AVX512BITALG__
  extensions.push_back("avx512_bitalg");
#endif
#ifdef __AVX512VPOPCNTDQ__
  extensions.push_back("avx512_vpopcntdq");
#endif
#ifdef __AVX512FP16__
  extensions.push_back("avx512_fp16");
#endif
#ifdef __AVXVNNI__
  extensions.push_back("avx_vnni");
#endif
#ifdef __VAES__
  extensions.push_back("vaes");
#endif
#ifdef __VPCLMULQDQ__
  extensions.push_back("vpclmulqdq");
#endif
#ifdef __GFNI__
  extensions.push_back("gfni");
#endif
#ifdef __SHA__
  extensions.push_back("sha_ni");
#endif
#ifdef __AES__
  extensions.push_back("aes");
#endif
#ifdef __ADX__
  extensions.push_back("adx");
#endif
  if (!extensions.empty()) {
    absl::StrAppend(&isa.name, " with ", absl::StrJoin(extensions, " "), " (-march=native?)");
    isa.cpu_flags.insert(isa.cpu_flags.end(), extensions.begin(), extensions.end());
  }
  return isa;
}

absl::StatusOr<std::vector<std::string>> LibrariesFromLdd(const std::string& ldd_output) {
  std::vector<std::string> libraries;
  if (absl::StrContains(ldd_output, "not a dynamic executable")) return libraries;
  for (absl::string_view line : absl::StrSplit(ldd_output, '\n')) {
    line = absl::StripAsciiWhitespace(line);
    if (absl::StrContains(line, "not found")) {
      return absl::FailedPreconditionError(absl::StrCat("ldd says '", line, "'"));
    }
    const size_t arrow = line.find(" => ");
    if (arrow == absl::string_view::npos) continue;  // the vDSO, the loader
    const absl::string_view name = line.substr(0, arrow);
    absl::string_view path = line.substr(arrow + 4);
    path = path.substr(0, path.find(" ("));
    if (!name.empty() && !path.empty()) libraries.push_back(absl::StrCat(name, " ", path));
  }
  return libraries;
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

std::string ArrayScript(const SubmittedArray& array, const std::string& binary_dir,
                        const BuildIsa& isa, int memory_mb, const std::string& time_limit,
                        int max_concurrent, const std::string& log_dir,
                        const std::string& submitted_as) {
  std::string script = absl::StrFormat(
      "#!/bin/bash\n"
      "#SBATCH --job-name=ctxrl-%s\n"
      "#SBATCH --array=0-%d%s\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task=1\n"
      "#SBATCH --mem=%dM\n",
      array.env, array.tasks - 1, max_concurrent > 0 ? absl::StrCat("%", max_concurrent) : "",
      memory_mb);
  if (!time_limit.empty()) absl::StrAppend(&script, "#SBATCH --time=", time_limit, "\n");
  absl::StrAppendFormat(
      &script,
      "#SBATCH --output=%s/slurm-%%A_%%a.log\n"
      "# One run of a ctxrl sweep per task: line TASK + 1 of the tasks file, a //rl:train\n"
      "# command (which resumes from the run's state if it has one) run by the copy of the\n"
      "# binary made at submission, built for %s. Submitted as:\n"
      "#   %s\n"
      "set -euo pipefail\n"
      "bin=%s\n"
      "tasks=%s\n",
      log_dir, isa.name, submitted_as, ShellQuote(binary_dir), ShellQuote(array.tasks_path));
  absl::StrAppend(
      &script, NodeCheck(isa),
      "# the copy reads the runfiles beside it, not those of the process that submitted it\n"
      "unset RUNFILES_DIR RUNFILES_MANIFEST_FILE RUNFILES_MANIFEST_ONLY JAVA_RUNFILES\n"
      "command=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" \"${tasks}\")\n"
      "eval \"exec ${command}\"\n");
  return script;
}

absl::StatusOr<SlurmSubmission> SubmitToSlurm(const std::vector<PlannedRun>& runs,
                                              const TrainBinary& train, const std::string& out,
                                              const SlurmOptions& options) {
  const std::string slurm_dir = absl::StrCat(out, "/slurm");
  const std::string log_dir = absl::StrCat(out, "/logs");
  SlurmSubmission submission;
  submission.source = train.path;
  submission.isa = ThisBuildIsa();
  CTXRL_ASSIGN_OR_RETURN(const std::vector<CopiedFile> files, ReadBinary(train));
  submission.runfiles = static_cast<int>(files.size()) - 1;
  submission.binary_dir = absl::StrCat(slurm_dir, "/bin/", ContentHash(files));
  const std::string copied_train = absl::StrCat(submission.binary_dir, "/train");

  // env -> its runs' commands and time limit, envs in the sweep's order
  std::vector<std::string> envs;
  std::map<std::string, std::vector<std::string>> commands;
  std::map<std::string, int> limit_minutes;
  for (const PlannedRun& run : runs) {
    if (!commands.count(run.env)) envs.push_back(run.env);
    std::vector<std::string> words;
    for (const std::string& word : TrainCommand(copied_train, run, out)) {
      words.push_back(ShellQuote(word));
    }
    // each task's output also goes to the run's own log, as with the local backend
    words.push_back(absl::StrCat(
        ">> ", ShellQuote(absl::StrCat(log_dir, "/",
                                       results::RunFileStem(run.env, run.label, run.seed),
                                       ".log")),
        " 2>&1"));
    commands[run.env].push_back(absl::StrJoin(words, " "));
    // an array's tasks share one limit: its dearest run's
    int& limit = limit_minutes[run.env];
    limit = std::max(limit,
                     TaskTimeLimitMinutes(run.env, run.method, run.config.schedule().total_steps()));
  }
  const bool own_time = SetsTimeLimit(options.extra_args);
  for (const std::string& env : envs) {
    SubmittedArray array;
    array.env = env;
    array.tasks = static_cast<int>(commands[env].size());
    array.task_lines = absl::StrCat(absl::StrJoin(commands[env], "\n"), "\n");
    // named by its contents: a resubmission never rewrites the list a queued array reads
    array.tasks_path = absl::StrFormat("%s/%s.%016x.tasks", slurm_dir, env,
                                       Fnv1a64(array.task_lines));
    array.script_path = absl::StrCat(slurm_dir, "/", env, ".sbatch");
    array.sbatch_command = {options.sbatch, "--parsable"};
    if (options.wait) array.sbatch_command.push_back("--wait");
    array.sbatch_command.insert(array.sbatch_command.end(), options.extra_args.begin(),
                                options.extra_args.end());
    array.sbatch_command.push_back(array.script_path);
    std::vector<std::string> quoted;
    for (const std::string& word : array.sbatch_command) quoted.push_back(ShellQuote(word));
    array.script = ArrayScript(array, submission.binary_dir, submission.isa, TaskMemoryMb(env),
                               own_time ? "" : SlurmDuration(limit_minutes[env]),
                               options.max_concurrent, log_dir, absl::StrJoin(quoted, " "));
    submission.arrays.push_back(std::move(array));
  }
  if (options.dry_run) return submission;

  CTXRL_RETURN_IF_ERROR(MakeDirectories(absl::StrCat(slurm_dir, "/bin")));
  CTXRL_RETURN_IF_ERROR(MakeDirectories(log_dir));
  CTXRL_ASSIGN_OR_RETURN(const auto copy,
                         MakeCopy(files, submission.binary_dir, submission.isa));
  submission.reused = copy.first;
  submission.libraries = copy.second;

  std::map<pid_t, size_t> submitting;  // sbatch pid -> array
  for (size_t i = 0; i < submission.arrays.size(); ++i) {
    const SubmittedArray& array = submission.arrays[i];
    CTXRL_RETURN_IF_ERROR(WriteFileAtomically(array.tasks_path, array.task_lines));
    CTXRL_RETURN_IF_ERROR(WriteFileAtomically(array.script_path, array.script));
    const std::string submit_log = absl::StrCat(slurm_dir, "/", array.env, ".sbatch.out");
    CTXRL_RETURN_IF_ERROR(WriteFileAtomically(submit_log, ""));
    absl::StatusOr<pid_t> pid = StartProcess(array.sbatch_command, submit_log, /*core=*/-1);
    if (!pid.ok()) {
      return absl::UnavailableError(
          absl::StrCat("cannot start '", options.sbatch, "': ", pid.status().message()));
    }
    submitting[*pid] = i;
  }
  // every sbatch at once: with --wait, each returns when its array has ended
  while (!submitting.empty()) {
    CTXRL_ASSIGN_OR_RETURN(const Finished done, WaitForAny());
    auto it = submitting.find(done.pid);
    if (it == submitting.end()) continue;
    SubmittedArray& array = submission.arrays[it->second];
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
        const std::string time_hint =
            own_time ? ""
                     : absl::StrCat("; the script asks for --time=",
                                    SlurmDuration(limit_minutes[array.env]),
                                    " from its runs' measured cost, --slurm_arg=--time=... "
                                    "asks for another");
        return absl::UnavailableError(absl::StrCat("sbatch refused the ", array.env,
                                                   " array (", done.how, "): ", LastLine(said),
                                                   " (script ", array.script_path, time_hint,
                                                   ")"));
      }
      array.succeeded = false;  // waited, and some task failed
      array.how = done.how;
    }
  }
  return submission;
}

std::string DryRunText(const SlurmSubmission& submission) {
  std::string text = absl::StrCat(
      "dry run: nothing is copied, written or submitted. The binary ", submission.source,
      " (built for ", submission.isa.name, ") and its ", submission.runfiles,
      " runfiles would go to ", submission.binary_dir, "/ with the list of its libraries; ",
      submission.arrays.size(), " job array", submission.arrays.size() == 1 ? "" : "s", ":\n");
  for (const SubmittedArray& array : submission.arrays) {
    std::vector<std::string> quoted;
    for (const std::string& word : array.sbatch_command) quoted.push_back(ShellQuote(word));
    absl::StrAppend(&text, "\n==> ", array.env, ": ", array.tasks, " task",
                    array.tasks == 1 ? "" : "s", ", submitted with <==\n",
                    absl::StrJoin(quoted, " "), "\n\n==> ", array.script_path, " <==\n",
                    array.script, "\n==> ", array.tasks_path, " <==\n", array.task_lines);
  }
  return text;
}

}  // namespace ctxrl::eval
