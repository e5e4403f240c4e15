#include "eval/slurm_backend.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "base/file_io.h"
#include "base/status_matchers.h"
#include "eval/sweep.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::eval {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;

std::string Temp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

bool Exists(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0;
}

// Runs `command` through bash; its exit code.
int Bash(const std::string& command) {
  const int status = std::system(absl::StrCat("bash -c ", ShellQuote(command)).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void WriteExecutable(const std::string& path, const std::string& contents) {
  ASSERT_OK(WriteFileAtomically(path, contents));
  ::chmod(path.c_str(), 0755);
}

// What a shell makes of `words`, one per line.
std::string ThroughTheShell(const std::vector<std::string>& words) {
  std::vector<std::string> quoted;
  for (const std::string& word : words) quoted.push_back(ShellQuote(word));
  const std::string script = Temp("quote.sh"), output = Temp("quote.out");
  EXPECT_OK(WriteFileAtomically(
      script, absl::StrCat("printf '%s\\n' ", absl::StrJoin(quoted, " "), " > ", output, "\n")));
  EXPECT_EQ(std::system(absl::StrCat("bash ", script).c_str()), 0);
  return ReadFile(output).value_or("");
}

TEST(SlurmBackendTest, ShellQuotingSurvivesTheShell) {
  const std::vector<std::string> words = {
      "plain", "--config=sac { total_steps: 5 }", "it's", "$HOME", "a\"b", "--label=DMA*-SH [x]",
      "semi;colon", "--config=a: 1\nb: 'x\\y'\n\ttab"};
  EXPECT_EQ(ThroughTheShell(words), absl::StrCat(absl::StrJoin(words, "\n"), "\n"));
  EXPECT_EQ(ShellQuote("--seed=3"), "--seed=3");
  EXPECT_EQ(ShellQuote("a\nb").find('\n'), std::string::npos);
}

std::vector<PlannedRun> Runs() {
  std::vector<PlannedRun> runs;
  for (const std::string env : {"di", "walker"}) {
    for (int seed : {0, 1}) {
      PlannedRun run;
      run.env = env;
      run.method = "dr";
      run.label = "DR";
      run.seed = seed;
      runs.push_back(run);
    }
  }
  return runs;
}

// A stand-in for //rl:train: a dynamically linked executable (a copy of /bin/true) with a
// runfiles tree holding a data file behind a symlink, a subdirectory and Bazel's MANIFEST.
TrainBinary FakeTrain(const std::string& name) {
  const std::string dir = Temp(name);
  TrainBinary train;
  train.path = dir + "/train";
  train.runfiles_dir = dir + "/train.runfiles";
  EXPECT_OK(MakeDirectories(train.runfiles_dir + "/ctxrl/envs"));
  EXPECT_OK(WriteFileAtomically(dir + "/cartpole.xml", "<mujoco/>\n"));
  ::unlink((train.runfiles_dir + "/ctxrl/envs/cartpole.xml").c_str());
  EXPECT_EQ(::symlink((dir + "/cartpole.xml").c_str(),
                      (train.runfiles_dir + "/ctxrl/envs/cartpole.xml").c_str()),
            0);
  EXPECT_OK(WriteFileAtomically(train.runfiles_dir + "/MANIFEST",
                                "ctxrl/envs/cartpole.xml " + dir + "/cartpole.xml\n"));
  EXPECT_OK(WriteFileAtomically(train.path, ReadFile("/bin/true").value_or("")));
  ::chmod(train.path.c_str(), 0755);
  return train;
}

// A stand-in for sbatch: records its arguments one per line, prints `output`, exits with
// `code`.
std::string FakeSbatch(const std::string& name, const std::string& output, int code) {
  const std::string path = Temp(name);
  WriteExecutable(path, absl::StrCat("#!/bin/bash\nprintf '%s\\n' \"$@\" >> ", path,
                                     ".calls\necho '", output, "'\nexit ", code, "\n"));
  return path;
}

std::vector<std::string> Lines(const std::string& text) {
  return absl::StrSplit(text, '\n', absl::SkipEmpty());
}

TEST(SlurmBackendTest, OneArrayPerEnvOneTaskPerRunWithThatEnvsMemory) {
  const std::string out = Temp("sweep");
  SlurmOptions options;
  options.sbatch = FakeSbatch("sbatch_ok", "42;cluster", 0);
  options.extra_args = {"--partition=cpu"};
  ASSERT_OK_AND_ASSIGN(const SlurmSubmission submission,
                       SubmitToSlurm(Runs(), FakeTrain("train_ok"), out, options));
  const std::vector<SubmittedArray>& arrays = submission.arrays;
  ASSERT_EQ(arrays.size(), 2u);
  EXPECT_EQ(arrays[0].env, "di");
  EXPECT_EQ(arrays[1].env, "walker");
  for (const SubmittedArray& array : arrays) {
    EXPECT_EQ(array.job_id, "42");
    EXPECT_EQ(array.tasks, 2);
    EXPECT_TRUE(array.succeeded);
  }
  ASSERT_OK_AND_ASSIGN(const std::string script, ReadFile(out + "/slurm/walker.sbatch"));
  EXPECT_EQ(script, arrays[1].script);
  EXPECT_THAT(script, HasSubstr("#SBATCH --array=0-1\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --cpus-per-task=1\n"));
  EXPECT_THAT(script, HasSubstr(absl::StrCat("#SBATCH --mem=", TaskMemoryMb("walker"), "M\n")));
  EXPECT_THAT(script, HasSubstr("tasks=" + arrays[1].tasks_path + "\n"));
  ASSERT_OK_AND_ASSIGN(const std::string tasks, ReadFile(arrays[0].tasks_path));
  EXPECT_EQ(tasks, arrays[0].task_lines);
  const std::vector<std::string> lines = Lines(tasks);
  ASSERT_EQ(lines.size(), 2u);
  // the tasks run the copy, not the binary they were submitted from
  EXPECT_THAT(lines[1], HasSubstr(submission.binary_dir + "/train --env=di --method=dr --seed=1"));
  EXPECT_THAT(lines[1], HasSubstr(">> " + out + "/logs/di__DR__seed1.log 2>&1"));
  ASSERT_OK_AND_ASSIGN(const std::string calls, ReadFile(options.sbatch + ".calls"));
  EXPECT_THAT(calls, HasSubstr("--parsable\n--partition=cpu\n" + out + "/slurm/di.sbatch\n"));
  EXPECT_LT(TaskMemoryMb("di"), TaskMemoryMb("walker"));
}

TEST(SlurmBackendTest, TheBinaryAndItsRunfilesTravelAndAreReusedByContent) {
  const std::string out = Temp("travel");
  const TrainBinary train = FakeTrain("train_travel");
  SlurmOptions options;
  options.sbatch = FakeSbatch("sbatch_travel", "5", 0);
  ASSERT_OK_AND_ASSIGN(const SlurmSubmission first, SubmitToSlurm(Runs(), train, out, options));
  EXPECT_FALSE(first.reused);
  EXPECT_EQ(first.runfiles, 1);  // the MANIFEST stays behind
  EXPECT_THAT(first.binary_dir, ::testing::MatchesRegex(".*/slurm/bin/[0-9a-f]{16}"));
  const std::string copy = first.binary_dir;
  ASSERT_OK_AND_ASSIGN(const std::string binary, ReadFile(copy + "/train"));
  EXPECT_EQ(binary, ReadFile("/bin/true").value_or(""));
  EXPECT_EQ(::access((copy + "/train").c_str(), X_OK), 0);
  // a file, not the symlink: the copy holds its own bytes
  const std::string mjcf = copy + "/train.runfiles/ctxrl/envs/cartpole.xml";
  struct stat info;
  ASSERT_EQ(::lstat(mjcf.c_str(), &info), 0);
  EXPECT_TRUE(S_ISREG(info.st_mode));
  EXPECT_EQ(ReadFile(mjcf).value_or(""), "<mujoco/>\n");
  EXPECT_FALSE(Exists(copy + "/train.runfiles/MANIFEST"));
  ASSERT_OK_AND_ASSIGN(const std::string libraries, ReadFile(copy + "/libraries.txt"));
  EXPECT_THAT(libraries, ::testing::ContainsRegex("(^|\n)libc\\.so\\.6 /[^\n]*libc\\.so\\.6\n"));
  EXPECT_EQ(first.libraries, static_cast<int>(Lines(libraries).size()));
  ASSERT_OK_AND_ASSIGN(const std::string build, ReadFile(copy + "/build.txt"));
  EXPECT_THAT(build, HasSubstr("source " + train.path + "\n"));
  EXPECT_THAT(build, HasSubstr("isa " + ThisBuildIsa().name + "\n"));

  // the same content: the same copy, left as it was
  ASSERT_OK(WriteFileAtomically(copy + "/marker", "kept"));
  ASSERT_OK_AND_ASSIGN(const SlurmSubmission again, SubmitToSlurm(Runs(), train, out, options));
  EXPECT_TRUE(again.reused);
  EXPECT_EQ(again.binary_dir, copy);
  EXPECT_TRUE(Exists(copy + "/marker"));
  // a rebuild (here of a runfile): a new copy beside the one queued tasks may still run
  ASSERT_OK(WriteFileAtomically(Temp("train_travel/cartpole.xml"), "<mujoco model='new'/>\n"));
  ASSERT_OK_AND_ASSIGN(const SlurmSubmission rebuilt, SubmitToSlurm(Runs(), train, out, options));
  EXPECT_FALSE(rebuilt.reused);
  EXPECT_NE(rebuilt.binary_dir, copy);
  EXPECT_EQ(ReadFile(mjcf).value_or(""), "<mujoco/>\n");
  EXPECT_THAT(rebuilt.arrays[0].task_lines, HasSubstr(rebuilt.binary_dir + "/train "));
}

TEST(SlurmBackendTest, RunfilesComeFromAManifestWhenThereIsOne) {
  const TrainBinary tree = FakeTrain("train_manifest");
  TrainBinary train;
  train.path = tree.path;
  train.runfiles_manifest = Temp("train_manifest/train.runfiles_manifest");
  ASSERT_OK(WriteFileAtomically(
      train.runfiles_manifest,
      absl::StrCat("ctxrl/envs/walker.xml ", Temp("train_manifest/cartpole.xml"), "\n",
                   "ctxrl/empty/__init__.py \n")));
  SlurmOptions options;
  options.sbatch = FakeSbatch("sbatch_manifest", "6", 0);
  ASSERT_OK_AND_ASSIGN(const SlurmSubmission submission,
                       SubmitToSlurm(Runs(), train, Temp("manifest_out"), options));
  EXPECT_EQ(submission.runfiles, 2);
  EXPECT_EQ(ReadFile(submission.binary_dir + "/train.runfiles/ctxrl/envs/walker.xml").value_or(""),
            "<mujoco/>\n");
  EXPECT_TRUE(Exists(submission.binary_dir + "/train.runfiles/ctxrl/empty/__init__.py"));

  train.runfiles_manifest = Temp("train_manifest/missing_manifest");
  EXPECT_THAT(SubmitToSlurm(Runs(), train, Temp("manifest_out"), options),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("missing_manifest")));
}

TEST(SlurmBackendTest, ExtraArgsReachSbatchIntactAndTheUsersTimeWins) {
  SlurmOptions options;
  options.sbatch = FakeSbatch("sbatch_args", "8", 0);
  options.extra_args = {"--exclude=n1,n2", "--comment=a b,c", "--export=ALL,X=1"};
  options.max_concurrent = 3;
  ASSERT_OK_AND_ASSIGN(const SlurmSubmission submission,
                       SubmitToSlurm(Runs(), FakeTrain("train_args"), Temp("args"), options));
  ASSERT_OK_AND_ASSIGN(const std::string calls, ReadFile(options.sbatch + ".calls"));
  EXPECT_THAT(calls, HasSubstr("--parsable\n--exclude=n1,n2\n--comment=a b,c\n--export=ALL,X=1\n"));
  const std::string& script = submission.arrays[1].script;
  EXPECT_THAT(script, HasSubstr("#SBATCH --array=0-1%3\n"));
  EXPECT_THAT(script, HasSubstr("'--comment=a b,c'"));  // recorded in the script, quoted
  // no --time given: the walker array's from the measured cost of DR on walker
  EXPECT_THAT(script, HasSubstr(absl::StrCat(
                          "#SBATCH --time=",
                          SlurmDuration(TaskTimeLimitMinutes("walker", "dr", 100000)), "\n")));
  for (const std::vector<std::string>& own :
       std::vector<std::vector<std::string>>{{"--time=4:00:00"}, {"--time", "60"}, {"-t", "60"},
                                             {"-t60"}}) {
    options.extra_args = own;
    ASSERT_OK_AND_ASSIGN(const SlurmSubmission mine,
                         SubmitToSlurm(Runs(), FakeTrain("train_args"), Temp("args"), options));
    EXPECT_THAT(mine.arrays[0].script, Not(HasSubstr("#SBATCH --time"))) << own[0];
  }
  EXPECT_FALSE(SetsTimeLimit({"--time-min=30", "--test-only"}));
}

TEST(SlurmBackendTest, TimeLimitsFollowTheMeasuredCosts) {
  // 3x the measured cost plus 30 minutes, in steps of 15 minutes
  EXPECT_EQ(TaskTimeLimitMinutes("di", "dr", 100000), 90);             // 17 min measured
  EXPECT_EQ(TaskTimeLimitMinutes("di", "dma_star_sh", 100000), 240);   // 66
  EXPECT_EQ(TaskTimeLimitMinutes("di", "amago", 100000), 1650);        // ~9 h
  EXPECT_EQ(TaskTimeLimitMinutes("di", "amago_reduced", 100000), 120);  // ~30 min
  EXPECT_EQ(TaskTimeLimitMinutes("walker", "dma_star_sh", 200000), 630);
  // a smaller budget keeps the limit, a larger one scales it
  EXPECT_EQ(TaskTimeLimitMinutes("di", "dr", 400), 90);
  EXPECT_EQ(TaskTimeLimitMinutes("di", "dr", 200000), 165);
  EXPECT_EQ(TaskTimeLimitMinutes("walker", "dr", 200000), TaskTimeLimitMinutes("walker", "dr", 0));
  EXPECT_LT(TaskTimeLimitMinutes("di", "dr", 100000),
            TaskTimeLimitMinutes("di", "dma_star", 100000));
  EXPECT_LT(TaskTimeLimitMinutes("di", "dma_star", 100000),
            TaskTimeLimitMinutes("di", "da", 100000));
  EXPECT_LT(TaskTimeLimitMinutes("di", "dma_star_sh", 100000),
            TaskTimeLimitMinutes("walker", "dma_star_sh", 200000));
  EXPECT_LT(TaskTimeLimitMinutes("di", "amago", 100000),
            TaskTimeLimitMinutes("cartpole", "amago", 100000));
  // the reachers (estimated, 2x DI's cost at their 200 000 steps; K = 128 for Amago)
  EXPECT_EQ(TaskTimeLimitMinutes("reacher_easy", "dr", 200000), 135);  // 3 * 34 + 30 = 132
  EXPECT_EQ(TaskTimeLimitMinutes("reacher_hard", "dr", 200000), 135);
  EXPECT_EQ(TaskTimeLimitMinutes("reacher_easy", "dr", 400000), 270);
  EXPECT_GT(MeasuredRunMinutes("reacher_easy", "amago"), 6 * MeasuredRunMinutes("di", "amago"));
  EXPECT_EQ(TaskMemoryMb("reacher_easy"), TaskMemoryMb("cartpole"));
  // the cheetah (estimated as walker: 3x DI's cost at 200 000 steps)
  EXPECT_EQ(TaskTimeLimitMinutes("cheetah_run", "dr", 200000), 195);  // 3 * 51 + 30 = 183
  EXPECT_EQ(TaskTimeLimitMinutes("cheetah_run", "dr", 200000),
            TaskTimeLimitMinutes("walker", "dr", 200000));
  EXPECT_GT(MeasuredRunMinutes("cheetah_run", "amago"), 6 * MeasuredRunMinutes("di", "amago"));
  EXPECT_EQ(TaskMemoryMb("cheetah_run"), TaskMemoryMb("walker"));
  // walker2d (estimated: 7.5x DI's cost at its 500 000 steps)
  EXPECT_EQ(TaskTimeLimitMinutes("walker2d", "dr", 500000), 420);  // 3 * 127.5 + 30 = 412.5
  EXPECT_EQ(TaskTimeLimitMinutes("walker2d", "dr", 1000000), 825);
  // hopper (estimated as walker2d)
  EXPECT_EQ(TaskTimeLimitMinutes("hopper", "dr", 500000), 420);
  EXPECT_EQ(TaskMemoryMb("hopper"), TaskMemoryMb("walker2d"));
  // an unknown method costs as DMA*-SH
  EXPECT_EQ(TaskTimeLimitMinutes("di", "new_method", 100000), 240);
  EXPECT_EQ(SlurmDuration(90), "01:30:00");
  EXPECT_EQ(SlurmDuration(1650), "1-03:30:00");
  EXPECT_EQ(SlurmDuration(15), "00:15:00");
}

TEST(SlurmBackendTest, ADryRunWritesCopiesAndSubmitsNothing) {
  const std::string out = Temp("dry");
  SlurmOptions options;
  options.sbatch = FakeSbatch("sbatch_dry", "9", 0);
  options.dry_run = true;
  options.extra_args = {"--exclude=n1,n2"};
  ASSERT_OK_AND_ASSIGN(const SlurmSubmission submission,
                       SubmitToSlurm(Runs(), FakeTrain("train_dry"), out, options));
  EXPECT_FALSE(Exists(out));
  EXPECT_FALSE(Exists(options.sbatch + ".calls"));
  const std::string text = DryRunText(submission);
  EXPECT_THAT(text, ::testing::StartsWith("dry run: nothing is copied, written or submitted."));
  EXPECT_THAT(text, HasSubstr(options.sbatch + " --parsable --exclude=n1,n2 " + out +
                              "/slurm/di.sbatch\n"));
  EXPECT_THAT(text, HasSubstr("==> " + out + "/slurm/walker.sbatch <==\n#!/bin/bash\n"));
  EXPECT_THAT(text, HasSubstr(submission.arrays[1].script));
  EXPECT_THAT(text, HasSubstr("==> " + submission.arrays[0].tasks_path + " <==\n" +
                              submission.arrays[0].task_lines));
}

TEST(SlurmBackendTest, ARefusedArrayIsUnavailableWithWhatSbatchSaid) {
  SlurmOptions options;
  options.sbatch = FakeSbatch("sbatch_refuses", "sbatch: error: invalid partition specified", 1);
  EXPECT_THAT(SubmitToSlurm(Runs(), FakeTrain("train_refused"), Temp("refused"), options),
              StatusIs(absl::StatusCode::kUnavailable,
                       ::testing::AllOf(HasSubstr("invalid partition"),
                                        HasSubstr("asks for --time="))));
  options.sbatch = Temp("no_such_sbatch");
  EXPECT_THAT(SubmitToSlurm(Runs(), FakeTrain("train_refused"), Temp("missing"), options),
              StatusIs(absl::StatusCode::kUnavailable, HasSubstr("cannot run")));
  TrainBinary gone;
  gone.path = Temp("no_such_train");
  EXPECT_THAT(SubmitToSlurm(Runs(), gone, Temp("gone"), options),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("no_such_train")));
}

TEST(SlurmBackendTest, WaitingReportsAnArrayWithFailedTasks) {
  SlurmOptions options;
  options.sbatch = FakeSbatch("sbatch_task_failed", "7", 1);
  options.wait = true;
  ASSERT_OK_AND_ASSIGN(const SlurmSubmission submission,
                       SubmitToSlurm(Runs(), FakeTrain("train_wait"), Temp("waited"), options));
  ASSERT_EQ(submission.arrays.size(), 2u);
  EXPECT_FALSE(submission.arrays[0].succeeded);
  EXPECT_EQ(submission.arrays[0].job_id, "7");
  ASSERT_OK_AND_ASSIGN(const std::string calls, ReadFile(options.sbatch + ".calls"));
  EXPECT_THAT(calls, HasSubstr("--parsable\n--wait\n"));
}

// Submits one DI run of the fake train; the script of its array.
SubmittedArray Submitted(const std::string& name) {
  SlurmOptions options;
  options.sbatch = FakeSbatch("sbatch_" + name, "3", 0);
  std::vector<PlannedRun> runs = Runs();
  runs.resize(1);
  absl::StatusOr<SlurmSubmission> submission =
      SubmitToSlurm(runs, FakeTrain("train_" + name), Temp(name), options);
  EXPECT_OK(submission.status());
  return submission.ok() ? submission->arrays[0] : SubmittedArray();
}

// Runs `script` as Slurm would run task 0 on node n3, with `path` before PATH; its exit code
// and what it printed.
int RunTask(const std::string& script, const std::string& path, std::string* printed) {
  const std::string output = Temp("task.out");
  const int code = Bash(absl::StrCat("SLURM_ARRAY_TASK_ID=0 SLURMD_NODENAME=n3 PATH=", path,
                                     ":$PATH bash ", script, " > ", output, " 2>&1"));
  *printed = ReadFile(output).value_or("");
  return code;
}

TEST(SlurmBackendTest, ATaskChecksItsNodeFirstAndFailsWithOneLine) {
  const SubmittedArray array = Submitted("node");
  const std::string script = Temp("node/slurm/di.sbatch");
  std::string printed;
  // this machine built the binary: it can run it (the fake train exits 0)
  EXPECT_EQ(RunTask(script, "/nonexistent", &printed), 0) << printed;
  EXPECT_EQ(printed, "");

  // a node whose loader does not find libc.so.6
  const std::string missing = Temp("node_missing_libc");
  ASSERT_OK(MakeDirectories(missing));
  WriteExecutable(missing + "/ldd",
                  "#!/bin/bash\n/usr/bin/ldd \"$@\" | sed 's/libc.so.6 => .*/libc.so.6 => not "
                  "found/'\n");
  EXPECT_EQ(RunTask(script, missing, &printed), kExitNodeCannotRun);
  EXPECT_EQ(printed, "node n3 cannot run this binary: libc.so.6 not found\n");

  // one whose glibc is too old for the binary
  const std::string old = Temp("node_old_glibc");
  ASSERT_OK(MakeDirectories(old));
  WriteExecutable(old + "/ldd",
                  "#!/bin/bash\n/usr/bin/ldd \"$@\"\necho \"$1: /lib/libc.so.6: version "
                  "\\`GLIBC_2.99' not found (required by $1)\"\n");
  EXPECT_EQ(RunTask(script, old, &printed), kExitNodeCannotRun);
  EXPECT_THAT(Lines(printed), ElementsAre(::testing::AllOf(
                                  ::testing::StartsWith("node n3 cannot run this binary: "),
                                  HasSubstr("GLIBC_2.99' not found"))));

  // one whose CPU lacks a feature of the build
  BuildIsa future;
  future.name = "x86-64-v9";
  future.cpu_flags = {"ctxrl_no_such_flag"};
  const std::string binary_dir = array.task_lines.substr(0, array.task_lines.find("/train "));
  const std::string future_script = Temp("node/future.sbatch");
  ASSERT_OK(WriteFileAtomically(
      future_script, ArrayScript(array, binary_dir, future, 1024, "", 0, Temp("node"), "sbatch")));
  EXPECT_EQ(RunTask(future_script, "/nonexistent", &printed), kExitNodeCannotRun);
  EXPECT_EQ(printed,
            "node n3 cannot run this binary: its CPU lacks ctxrl_no_such_flag (built for "
            "x86-64-v9)\n");

  // one that does not share OUT
  ASSERT_EQ(::rename(binary_dir.c_str(), (binary_dir + ".elsewhere").c_str()), 0);
  EXPECT_EQ(RunTask(script, "/nonexistent", &printed), kExitNodeCannotRun);
  EXPECT_THAT(Lines(printed), ElementsAre(HasSubstr("is not there (OUT must be on a file "
                                                    "system the nodes share)")));
}

TEST(SlurmBackendTest, TheBuildsCpuFeaturesAreThisMachines) {
  const BuildIsa isa = ThisBuildIsa();
#if defined(__AVX512F__)
  EXPECT_THAT(isa.name, ::testing::StartsWith("x86-64-v4"));
  EXPECT_THAT(isa.cpu_flags, ::testing::IsSupersetOf(
                                 {"avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl"}));
#elif defined(__AVX2__)
  EXPECT_THAT(isa.name, ::testing::StartsWith("x86-64-v3"));
  EXPECT_THAT(isa.cpu_flags, ::testing::Contains("avx2"));
#endif
  // this test runs on a machine that runs the build
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::stringstream text;
  text << cpuinfo.rdbuf();
  for (const std::string& flag : isa.cpu_flags) {
    EXPECT_THAT(text.str(), ::testing::ContainsRegex(absl::StrCat("[ \t]", flag, "([ \n]|$)")));
  }
}

TEST(SlurmBackendTest, LibrariesComeFromLddsResolvedLines) {
  ASSERT_OK_AND_ASSIGN(
      const std::vector<std::string> libraries,
      LibrariesFromLdd("\tlinux-vdso.so.1 (0x00007ffd)\n"
                       "\tlibmujoco.so.2.2.2 => /lib/x86_64-linux-gnu/libmujoco.so.2.2.2 (0x7f)\n"
                       "\tlibzz.so.1 => ./libzz.so.1 (0x7e)\n"
                       "\t/lib64/ld-linux-x86-64.so.2 (0x00007f53)\n"));
  EXPECT_THAT(libraries, ElementsAre("libmujoco.so.2.2.2 /lib/x86_64-linux-gnu/libmujoco.so.2.2.2",
                                     "libzz.so.1 ./libzz.so.1"));
  EXPECT_THAT(LibrariesFromLdd("\tlibmujoco.so.2.2.2 => not found\n"),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       HasSubstr("'libmujoco.so.2.2.2 => not found'")));
  ASSERT_OK_AND_ASSIGN(const std::vector<std::string> none,
                       LibrariesFromLdd("\tnot a dynamic executable\n"));
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace ctxrl::eval
