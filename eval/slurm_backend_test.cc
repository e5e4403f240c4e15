#include "eval/slurm_backend.h"

#include <sys/stat.h>

#include <cstdlib>
#include <string>
#include <vector>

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
using ::testing::HasSubstr;

std::string Temp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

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

// A stand-in for sbatch: records its arguments, prints `output`, exits with `code`.
std::string FakeSbatch(const std::string& name, const std::string& output, int code) {
  const std::string path = Temp(name);
  EXPECT_OK(WriteFileAtomically(
      path, absl::StrCat("#!/bin/bash\necho \"$@\" >> ", path, ".calls\necho '", output,
                         "'\nexit ", code, "\n")));
  ::chmod(path.c_str(), 0755);
  return path;
}

TEST(SlurmBackendTest, OneArrayPerEnvOneTaskPerRunWithThatEnvsMemory) {
  const std::string out = Temp("sweep");
  SlurmOptions options;
  options.sbatch = FakeSbatch("sbatch_ok", "42;cluster", 0);
  options.extra_args = {"--partition=cpu"};
  ASSERT_OK_AND_ASSIGN(const std::vector<SubmittedArray> arrays,
                       SubmitToSlurm(Runs(), "/bin/train", out, options));
  ASSERT_EQ(arrays.size(), 2u);
  EXPECT_EQ(arrays[0].env, "di");
  EXPECT_EQ(arrays[1].env, "walker");
  for (const SubmittedArray& array : arrays) {
    EXPECT_EQ(array.job_id, "42");
    EXPECT_EQ(array.tasks, 2);
    EXPECT_TRUE(array.succeeded);
  }
  ASSERT_OK_AND_ASSIGN(const std::string script, ReadFile(out + "/slurm/walker.sbatch"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --array=0-1\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --cpus-per-task=1\n"));
  EXPECT_THAT(script, HasSubstr(absl::StrCat("#SBATCH --mem=", TaskMemoryMb("walker"), "M\n")));
  ASSERT_OK_AND_ASSIGN(const std::string tasks, ReadFile(out + "/slurm/di.tasks"));
  const std::vector<std::string> lines = absl::StrSplit(tasks, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_THAT(lines[1], HasSubstr("/bin/train --env=di --method=dr --seed=1"));
  EXPECT_THAT(lines[1], HasSubstr(">> " + out + "/logs/di__DR__seed1.log 2>&1"));
  ASSERT_OK_AND_ASSIGN(const std::string calls, ReadFile(options.sbatch + ".calls"));
  EXPECT_THAT(calls, HasSubstr("--parsable --partition=cpu " + out + "/slurm/di.sbatch"));
  EXPECT_LT(TaskMemoryMb("di"), TaskMemoryMb("walker"));
}

TEST(SlurmBackendTest, ARefusedArrayIsUnavailableWithWhatSbatchSaid) {
  SlurmOptions options;
  options.sbatch = FakeSbatch("sbatch_refuses", "sbatch: error: invalid partition specified", 1);
  EXPECT_THAT(SubmitToSlurm(Runs(), "/bin/train", Temp("refused"), options),
              StatusIs(absl::StatusCode::kUnavailable, HasSubstr("invalid partition")));
  options.sbatch = Temp("no_such_sbatch");
  EXPECT_THAT(SubmitToSlurm(Runs(), "/bin/train", Temp("missing"), options),
              StatusIs(absl::StatusCode::kUnavailable, HasSubstr("cannot run")));
}

TEST(SlurmBackendTest, WaitingReportsAnArrayWithFailedTasks) {
  SlurmOptions options;
  options.sbatch = FakeSbatch("sbatch_task_failed", "7", 1);
  options.wait = true;
  ASSERT_OK_AND_ASSIGN(const std::vector<SubmittedArray> arrays,
                       SubmitToSlurm(Runs(), "/bin/train", Temp("waited"), options));
  ASSERT_EQ(arrays.size(), 2u);
  EXPECT_FALSE(arrays[0].succeeded);
  EXPECT_EQ(arrays[0].job_id, "7");
  ASSERT_OK_AND_ASSIGN(const std::string calls, ReadFile(options.sbatch + ".calls"));
  EXPECT_THAT(calls, HasSubstr("--parsable --wait"));
}

}  // namespace
}  // namespace ctxrl::eval
