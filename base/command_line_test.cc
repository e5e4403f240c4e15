#include "base/command_line.h"

#include <cstdint>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "base/status_matchers.h"
#include "gtest/gtest.h"

ABSL_FLAG(int64_t, test_steps, 5, "an integer flag");
ABSL_FLAG(bool, test_progress, true, "a boolean flag");
ABSL_FLAG(std::string, test_name, "", "a string flag");

namespace ctxrl {
namespace {

absl::Status Check(std::vector<std::string> arguments) {
  arguments.insert(arguments.begin(), "program");
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  return CheckCommandLine(static_cast<int>(argv.size()), argv.data());
}

TEST(CheckCommandLineTest, AcceptsEveryFormAbslAccepts) {
  EXPECT_THAT(Check({}), testing::IsOk());
  EXPECT_THAT(Check({"--test_steps=7", "--test_name=a=b", "--notest_progress"}), testing::IsOk());
  EXPECT_THAT(Check({"-test_steps", "8", "--test_progress", "positional"}), testing::IsOk());
  EXPECT_THAT(Check({"--test_progress=false", "--", "--not_a_flag"}), testing::IsOk());
}

TEST(CheckCommandLineTest, NamesTheArgumentThatIsNotAFlag) {
  const absl::Status status = Check({"--test_steps=1", "--test_stpes=2"});
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("'--test_stpes=2': no such flag"), std::string::npos)
      << status;
  // --no is only the negation of a boolean
  EXPECT_EQ(Check({"--notest_steps"}).code(), absl::StatusCode::kInvalidArgument);
}

TEST(CheckCommandLineTest, NamesTheValueThatDoesNotParse) {
  const absl::Status status = Check({"--test_steps=ten"});
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("'--test_steps=ten'"), std::string::npos) << status;
  EXPECT_EQ(Check({"--test_progress=maybe"}).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Check({"--test_steps"}).code(), absl::StatusCode::kInvalidArgument);  // no value
}

TEST(ExitCodeForTest, BadInputIsTwoAndAFailedRunIsOne) {
  EXPECT_EQ(ExitCodeFor(absl::InvalidArgumentError("x")), kExitBadInput);
  EXPECT_EQ(ExitCodeFor(absl::NotFoundError("x")), kExitBadInput);
  EXPECT_EQ(ExitCodeFor(absl::FailedPreconditionError("x")), kExitBadInput);
  EXPECT_EQ(ExitCodeFor(absl::OutOfRangeError("x")), kExitBadInput);
  EXPECT_EQ(ExitCodeFor(absl::InternalError("non-finite loss")), kExitFailed);
  EXPECT_EQ(ExitCodeFor(absl::ResourceExhaustedError("disk full")), kExitFailed);
}

}  // namespace
}  // namespace ctxrl
