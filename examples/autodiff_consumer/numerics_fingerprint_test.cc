// This workspace builds ctxrl's code with the numeric flags of its .bazelrc; the check below
// fails unless that code computes here what it computes in ctxrl's own build, bit for bit
// (ctxrl's fingerprint for each instruction set is committed in ctxrl's nn/testdata/).
#include <cstdlib>
#include <string>

#include "absl/status/status.h"
#include "gtest/gtest.h"
#include "nn/numerics_fingerprint.h"

namespace {

TEST(NumericsFingerprintTest, ThisBuildComputesCtxrlsBits) {
  const std::string golden = std::string(std::getenv("TEST_SRCDIR")) +
                             "/ctxrl/nn/testdata/numerics_fingerprint.txt";
  const absl::Status same = ctxrl::nn::CheckNumericsFingerprint(golden);
  EXPECT_TRUE(same.ok()) << same;
}

}  // namespace
