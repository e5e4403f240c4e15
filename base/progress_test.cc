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

TEST(ProgressTest, ALabelledBarPrintsWholeLinesThatStartWithItsLabel) {
  ::testing::internal::CaptureStderr();
  ProgressBar bar(/*enabled=*/true, 10, "dma_star");
  bar.Update(10, "train", "-");
  bar.Log("evaluation @10");
  bar.Finish();
  const std::string out = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out.rfind("dma_star: [train] step 10/10", 0), 0u) << out;
  EXPECT_NE(out.find("\ndma_star: evaluation @10\n"), std::string::npos) << out;
  EXPECT_EQ(out.find('\r'), std::string::npos) << out;
}

}  // namespace
}  // namespace ctxrl
