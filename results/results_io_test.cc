#include "results/results_io.h"

#include <dirent.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"

namespace ctxrl::results {
namespace {

using ::ctxrl::testing::IsOk;
using ::ctxrl::testing::StatusIs;
using ::testing::AnyOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;
using ::testing::StartsWith;

// A fresh, empty directory under the test's temporary directory.
std::string MakeTempDir(const std::string& name) {
  const char* root = std::getenv("TEST_TMPDIR");
  std::string dir = absl::StrCat(root != nullptr ? root : "/tmp", "/", name);
  ::mkdir(dir.c_str(), 0755);
  return dir;
}

std::vector<std::string> ListDir(const std::string& dir) {
  std::vector<std::string> names;
  DIR* handle = ::opendir(dir.c_str());
  while (handle != nullptr) {
    const dirent* entry = ::readdir(handle);
    if (entry == nullptr) break;
    std::string name = entry->d_name;
    if (name != "." && name != "..") names.push_back(name);
  }
  if (handle != nullptr) ::closedir(handle);
  std::sort(names.begin(), names.end());
  return names;
}

bool Exists(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0;
}

RunResult SmallRun(const std::string& env, const std::string& method, int seed) {
  RunResult run;
  run.set_env(env);
  run.set_method(method);
  run.set_seed(seed);
  run.set_config_text("env: \"" + env + "\"");
  Evaluation* evaluation = run.add_evaluations();
  evaluation->set_step(5000);
  SetEvaluation* set = evaluation->add_sets();
  set->set_set(CONTEXT_SET_TRAIN);
  ContextReturns* context = set->add_contexts();
  context->set_context_index(0);
  ContextValue* mass = context->add_values();
  mass->set_name("mass");
  mass->set_value(0.75);
  context->add_episode_returns(12.5);
  context->add_episode_returns(0.1 + 0.2);  // not exactly representable in decimal
  run.set_wall_time_seconds(3.25);
  run.set_ctxrl_version("0.1.0");
  run.set_ctxrl_commit("abc123");
  run.set_complete(true);
  return run;
}

TEST(ResultsIoTest, RoundTripsEveryField) {
  const std::string dir = MakeTempDir("round_trip");
  const RunResult run = SmallRun("di", "DMA*-SH", 3);
  ASSERT_OK_AND_ASSIGN(std::string path, WriteRunResultToDir(run, dir));
  EXPECT_EQ(path, dir + "/di__DMA-star-SH__seed3.runresult.pb");
  ASSERT_OK_AND_ASSIGN(RunResult read, ReadRunResult(path));
  EXPECT_EQ(read.SerializeAsString(), run.SerializeAsString());
  EXPECT_EQ(read.evaluations(0).sets(0).contexts(0).episode_returns(1), 0.1 + 0.2);
  // nothing but the result itself is left in the directory
  EXPECT_THAT(ListDir(dir), ElementsAre("di__DMA-star-SH__seed3.runresult.pb"));
}

TEST(ResultsIoTest, RewriteReplacesWholeFile) {
  const std::string dir = MakeTempDir("rewrite");
  const std::string path = dir + "/x.runresult.pb";
  RunResult first = SmallRun("ode", "DR", 0);
  first.set_config_text(std::string(10000, 'a'));  // a long file, then a short one
  ASSERT_OK(WriteRunResult(first, path));
  ASSERT_OK(WriteRunResult(SmallRun("ode", "DR", 1), path));
  ASSERT_OK_AND_ASSIGN(RunResult read, ReadRunResult(path));
  EXPECT_EQ(read.seed(), 1);
  EXPECT_EQ(read.config_text(), "env: \"ode\"");
}

TEST(ResultsIoTest, MissingDirectoryFailsNamingPath) {
  const std::string path = MakeTempDir("missing_parent") + "/no/such/dir/x.runresult.pb";
  EXPECT_THAT(WriteRunResult(SmallRun("di", "DR", 0), path),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr(path)));
  EXPECT_FALSE(Exists(path));
}

TEST(ResultsIoTest, UnwritableDirectoryFailsCleanly) {
  std::string dir = MakeTempDir("read_only");
  ASSERT_EQ(::chmod(dir.c_str(), 0555), 0);
  if (::access(dir.c_str(), W_OK) == 0) {
    // running as root, which ignores permission bits: sysfs refuses new files even to root
    dir = "/sys";
  }
  const std::string path = dir + "/x.runresult.pb";
  absl::Status status = WriteRunResult(SmallRun("di", "DR", 0), path);
  EXPECT_THAT(status, Not(IsOk()));
  EXPECT_THAT(std::string(status.message()), HasSubstr(path));
  EXPECT_FALSE(Exists(path));
}

TEST(ResultsIoTest, WriteThatRunsOutOfSpaceLeavesOldFileAndNoTemporary) {
  // RLIMIT_FSIZE makes write(2) fail part-way (EFBIG), the same path a full disk
  // (ENOSPC) takes; SIGXFSZ is ignored so the failure is an errno, not a signal.
  const std::string dir = MakeTempDir("full");
  const std::string path = dir + "/x.runresult.pb";
  ASSERT_OK(WriteRunResult(SmallRun("walker", "DR", 0), path));

  RunResult big = SmallRun("walker", "DR", 1);
  big.set_config_text(std::string(1 << 20, 'x'));
  struct rlimit saved;
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  struct rlimit limited = saved;
  limited.rlim_cur = 64 * 1024;
  auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limited), 0);
  absl::Status status = WriteRunResult(big, path);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &saved), 0);
  ::signal(SIGXFSZ, old_handler);

  EXPECT_THAT(status, StatusIs(absl::StatusCode::kOutOfRange, HasSubstr("cannot write")));
  EXPECT_THAT(std::string(status.message()), HasSubstr(path));
  ASSERT_OK_AND_ASSIGN(RunResult read, ReadRunResult(path));
  EXPECT_EQ(read.seed(), 0);
  EXPECT_THAT(ListDir(dir), ElementsAre("x.runresult.pb"));
}

TEST(ResultsIoTest, ReadingGarbageIsDataLoss) {
  const std::string path = MakeTempDir("garbage") + "/g.runresult.pb";
  ASSERT_OK(WriteFileAtomically(path, "\xff\xff\xff\xff this is not a proto"));
  EXPECT_THAT(ReadRunResult(path), StatusIs(absl::StatusCode::kDataLoss, HasSubstr(path)));
}

TEST(ResultsDirTest, ListsCompleteRunsAndReportsEverythingElse) {
  const std::string dir = MakeTempDir("listing");
  ASSERT_OK(WriteRunResultToDir(SmallRun("walker", "DR", 1), dir).status());
  ASSERT_OK(WriteRunResultToDir(SmallRun("di", "DR", 0), dir).status());
  ASSERT_OK(WriteRunResultToDir(SmallRun("di", "Concat", 0), dir).status());
  // a run still in progress
  RunResult running = SmallRun("ode", "DR", 0);
  running.set_complete(false);
  ASSERT_OK(WriteRunResultToDir(running, dir).status());
  // a truncated file: the first half of a complete run
  const std::string bytes = SmallRun("ode", "DR", 1).SerializeAsString();
  ASSERT_OK(
      WriteFileAtomically(dir + "/truncated.runresult.pb", bytes.substr(0, bytes.size() / 2)));
  // garbage
  ASSERT_OK(WriteFileAtomically(dir + "/garbage.runresult.pb", "\x08\xff\xff"));
  // a leftover temporary file, a second copy of a run, an unrelated file
  ASSERT_OK(WriteFileAtomically(dir + "/di__DR__seed0.runresult.pb.tmp.123.0", bytes));
  ASSERT_OK(WriteRunResult(SmallRun("di", "DR", 0), dir + "/copy.runresult.pb"));
  ASSERT_OK(WriteFileAtomically(dir + "/notes.txt", "hello"));
  ::mkdir((dir + "/subdir").c_str(), 0755);
  // a hidden file (a sweep's lock) is neither a run nor reported
  ASSERT_OK(WriteFileAtomically(dir + "/.sweep.lock", ""));

  ASSERT_OK_AND_ASSIGN(ResultsDir results, ResultsDir::Open(dir));
  ASSERT_EQ(results.runs().size(), 3u);
  EXPECT_EQ(results.runs()[0].method(), "Concat");
  EXPECT_EQ(results.runs()[1].env(), "di");
  EXPECT_EQ(results.runs()[1].method(), "DR");
  EXPECT_EQ(results.runs()[2].env(), "walker");
  // each run with the file it came from: the first of the two di / DR files by name
  EXPECT_THAT(results.run_paths(),
              ElementsAre(dir + "/di__Concat__seed0.runresult.pb", dir + "/copy.runresult.pb",
                          dir + "/walker__DR__seed1.runresult.pb"));

  std::vector<std::string> reasons;
  for (const SkippedFile& file : results.skipped()) {
    reasons.push_back(file.path.substr(dir.size() + 1) + " " + file.reason);
  }
  ASSERT_EQ(reasons.size(), 6u) << results.SkippedReport();
  // sorted by name; "copy" sorts before "di__DR" so the canonical file is the duplicate
  EXPECT_THAT(reasons[0], StartsWith("di__DR__seed0.runresult.pb duplicate: "));
  EXPECT_THAT(reasons[1], StartsWith("di__DR__seed0.runresult.pb.tmp.123.0 partial: "));
  EXPECT_THAT(reasons[2], StartsWith("garbage.runresult.pb corrupt: "));
  EXPECT_THAT(reasons[3], StartsWith("notes.txt unrecognised: "));
  EXPECT_THAT(reasons[4], StartsWith("ode__DR__seed0.runresult.pb partial: "));
  // depending on where the cut falls the bytes fail to parse or parse without `complete`
  EXPECT_THAT(reasons[5], AnyOf(StartsWith("truncated.runresult.pb corrupt: "),
                                StartsWith("truncated.runresult.pb partial: ")));
  EXPECT_THAT(results.SkippedReport(),
              HasSubstr("skipped " + dir + "/garbage.runresult.pb: corrupt"));
}

TEST(ResultsDirTest, EmptyDirectoryHasNoRunsAndNothingSkipped) {
  ASSERT_OK_AND_ASSIGN(ResultsDir results, ResultsDir::Open(MakeTempDir("empty")));
  EXPECT_THAT(results.runs(), IsEmpty());
  EXPECT_THAT(results.skipped(), IsEmpty());
  EXPECT_EQ(results.SkippedReport(), "");
}

TEST(ResultsDirTest, MissingDirectoryIsNotFound) {
  const std::string dir = MakeTempDir("parent") + "/absent";
  EXPECT_THAT(ResultsDir::Open(dir), StatusIs(absl::StatusCode::kNotFound, HasSubstr(dir)));
}

}  // namespace
}  // namespace ctxrl::results
