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

TEST(CheckCommandLineTest, LeavesAbslUsageFlagsToAbsl) {
  EXPECT_THAT(Check({"--help"}), testing::IsOk());
  EXPECT_THAT(Check({"--helpfull", "-helpshort", "--helppackage", "--version"}), testing::IsOk());
  EXPECT_THAT(Check({"--help=steps", "--helpmatch=test", "--helpon=command_line_test"}),
              testing::IsOk());
  EXPECT_THAT(Check({"--only_check_args", "--test_steps=3"}), testing::IsOk());
  // a usage flag takes no value from the next argument, which is checked as usual
  EXPECT_EQ(Check({"--help", "--test_steps=ten"}).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Check({"--helpme"}).code(), absl::StatusCode::kInvalidArgument);
}

std::vector<std::string> Values(std::vector<std::string> arguments, const std::string& name) {
  arguments.insert(arguments.begin(), "program");
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  return RepeatedFlagValues(static_cast<int>(argv.size()), argv.data(), name);
}

TEST(RepeatedFlagValuesTest, EveryOccurrenceInOrderWithItsCommas) {
  using V = std::vector<std::string>;
  EXPECT_EQ(Values({"--test_name=a,b", "--test_steps=3", "-test_name", "--x=1,2", "--test_name=",
                    "positional", "--test_name", "last"},
                   "test_name"),
            (V{"a,b", "--x=1,2", "", "last"}));
  // another flag's value in the next argument is that flag's, not an occurrence
  EXPECT_EQ(Values({"--test_steps", "--test_name=x", "--test_name=y"}, "test_name"), V{"y"});
  // nothing after "--", and a trailing name without its value
  EXPECT_EQ(Values({"--test_name=a", "--", "--test_name=b"}, "test_name"), V{"a"});
  EXPECT_EQ(Values({"--test_name"}, "test_name"), V{});
}

TEST(ExitCodeForTest, BadInputIsTwoAndAFailedRunIsOne) {
  EXPECT_EQ(ExitCodeFor(absl::InvalidArgumentError("x")), kExitBadInput);
  EXPECT_EQ(ExitCodeFor(absl::NotFoundError("x")), kExitBadInput);
  EXPECT_EQ(ExitCodeFor(absl::FailedPreconditionError("x")), kExitBadInput);
  EXPECT_EQ(ExitCodeFor(absl::OutOfRangeError("x")), kExitBadInput);
  EXPECT_EQ(ExitCodeFor(absl::InternalError("non-finite loss")), kExitFailed);
  EXPECT_EQ(ExitCodeFor(absl::ResourceExhaustedError("disk full")), kExitFailed);
}

// The one RunMain call of this binary: absl keeps the usage message and help mode for the
// process.
TEST(RunMainTest, HelpIsDoneWithoutRunning) {
  std::vector<std::string> arguments = {"program", "--helpfull"};
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  bool ran = false;
  ::testing::internal::CaptureStdout();
  const int code = RunMain(static_cast<int>(argv.size()), argv.data(), "program",
                           "checks RunMain's help; usage: program [--test_steps=N]", [&ran] {
                             ran = true;
                             return absl::InternalError("must not run");
                           });
  const std::string help = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(code, 0);
  EXPECT_FALSE(ran);
  EXPECT_NE(help.find("checks RunMain's help; usage: program"), std::string::npos) << help;
  EXPECT_NE(help.find("--test_steps (an integer flag); default: 5;"), std::string::npos) << help;
}

}  // namespace
}  // namespace ctxrl
