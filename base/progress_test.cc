#include "base/progress.h"

#include "gtest/gtest.h"

namespace ctxrl {
namespace {

TEST(ProgressTest, DurationsAreRoundedAndReadable) {
  EXPECT_EQ(FormatDuration(0.4), "0s");
  EXPECT_EQ(FormatDuration(42.0), "42s");
  EXPECT_EQ(FormatDuration(187.0), "3m07s");
  EXPECT_EQ(FormatDuration(3900.0), "1h05m");
}

TEST(ProgressTest, ADisabledBarPrintsNothing) {
  ::testing::internal::CaptureStderr();
  ProgressBar bar(/*enabled=*/false, 10);
  bar.Update(10, "train", "");
  bar.Log("evaluation");
  bar.Finish();
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(ProgressTest, TheLastStepAlwaysPrintsWithItsPhaseAndNote) {
  ::testing::internal::CaptureStderr();
  ProgressBar bar(/*enabled=*/true, 10);
  bar.Update(10, "train", "@10 train 5.0");
  const std::string out = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(out.find("[train] step 10/10"), std::string::npos) << out;
  EXPECT_NE(out.find("last eval: @10 train 5.0"), std::string::npos) << out;
}

}  // namespace
}  // namespace ctxrl
