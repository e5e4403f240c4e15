#include "base/file_lock.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <utility>

#include "absl/strings/str_cat.h"

#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

TEST(FileLockTest, ASecondHolderIsRefusedUntilTheFirstDiesEvenByKill9) {
  const std::string path = ::testing::TempDir() + "/held.lock";
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    absl::StatusOr<FileLock> lock = FileLock::Acquire(path, "the test directory");
    const char byte = lock.ok() ? '1' : '0';
    if (::write(ready[1], &byte, 1) != 1) ::_exit(1);
    ::pause();  // held until killed
    ::_exit(0);
  }
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  ASSERT_EQ(byte, '1');
  EXPECT_THAT(FileLock::Acquire(path, "the test directory"),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       HasSubstr(absl::StrCat("the test directory is in use by another process "
                                              "(pid ", child))));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_OK_AND_ASSIGN(FileLock lock, FileLock::Acquire(path, "the test directory"));
  // released when the holder goes out of scope
  { FileLock moved = std::move(lock); }
  EXPECT_OK(FileLock::Acquire(path, "the test directory").status());
}

TEST(FileLockTest, AnUnopenableLockFileIsAnErrnoError) {
  EXPECT_THAT(FileLock::Acquire("/nonexistent-dir/x.lock", "x"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("/nonexistent-dir/x.lock")));
}

}  // namespace
}  // namespace ctxrl
