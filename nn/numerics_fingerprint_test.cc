#include "nn/numerics_fingerprint.h"

#include <cstdlib>
#include <fstream>
#include <string>

#include "absl/status/status.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

// The sanitizer build (.bazelrc's asan: clang at -O1) computes other bits by design.
#if defined(__SANITIZE_ADDRESS__)
#define CTXRL_SANITIZER_BUILD 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CTXRL_SANITIZER_BUILD 1
#endif
#endif

namespace ctxrl::nn {
namespace {

using ::testing::HasSubstr;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(std::getenv("TEST_TMPDIR")) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// This build (ctxrl's own flags) computes the committed fingerprint; the consumer example runs
// the same check from its own workspace.
TEST(NumericsFingerprintTest, CtxrlsBuildMatchesTheCommittedFingerprint) {
#ifdef CTXRL_SANITIZER_BUILD
  GTEST_SKIP() << "a sanitizer build is not built with ctxrl's numeric flags";
#endif
  const std::string golden = std::string(std::getenv("TEST_SRCDIR")) +
                             "/ctxrl/nn/testdata/numerics_fingerprint.txt";
  EXPECT_OK(CheckNumericsFingerprint(golden));
  EXPECT_EQ(NumericsFingerprint(), NumericsFingerprint());  // a pure function of the build
}

TEST(NumericsFingerprintTest, AnotherDigestOrNoLineForThisBuildIsAnError) {
  const std::string isa = BuiltInstructionSet();
  const absl::Status other =
      CheckNumericsFingerprint(WriteTemp("other.txt", "# comment\n" + isa + " 0123456789abcdef\n"));
  EXPECT_EQ(other.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(other.message(), HasSubstr("ctxrl's is 0123456789abcdef"));
  EXPECT_THAT(other.message(), HasSubstr(NumericsFingerprint().substr(isa.size() + 1)));
  const absl::Status missing =
      CheckNumericsFingerprint(WriteTemp("missing.txt", "no-such-isa 0123456789abcdef\n"));
  EXPECT_EQ(missing.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(missing.message(), HasSubstr("no line for instruction set " + isa));
  EXPECT_EQ(CheckNumericsFingerprint("/nonexistent/golden.txt").code(),
            absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace ctxrl::nn
