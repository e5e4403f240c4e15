#include "tensor/exact_math.h"

#include <cmath>
#include <cstring>
#include <vector>

#include "Eigen/Core"
#include "base/rng.h"
#include "gtest/gtest.h"

namespace ctxrl::tensor {
namespace {

bool SameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Values over many binades, as Adam's second moments and LayerNorm's variances span them.
Eigen::ArrayXf Values() {
  Rng rng(1);
  Eigen::ArrayXf x(100000);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    x[i] = static_cast<float>(std::exp(-40.0 + 60.0 * rng.UniformDouble()));
  }
  return x;
}

TEST(ExactMathTest, SqrtIsCorrectlyRoundedOnEveryElement) {
  const Eigen::ArrayXf x = Values();
  const Eigen::ArrayXf y = x.unaryExpr(ExactSqrt());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    ASSERT_TRUE(SameBits(y[i], static_cast<float>(std::sqrt(static_cast<double>(x[i])))))
        << "sqrt(" << x[i] << ") = " << y[i];
  }
}

#ifdef EIGEN_VECTORIZE_AVX
TEST(ExactMathTest, EigensVectorisedSqrtIsAnApproximationThatExactSqrtAvoids) {
  // the reason ExactSqrt exists: Eigen's fast sqrt is not correctly rounded, so its bits come
  // from the CPU's approximate instruction
  const Eigen::ArrayXf x = Values();
  const Eigen::ArrayXf eigen = x.sqrt();
  int differ = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    differ += !SameBits(eigen[i], static_cast<float>(std::sqrt(static_cast<double>(x[i]))));
  }
  EXPECT_GT(differ, 0);
}
#endif

}  // namespace
}  // namespace ctxrl::tensor
