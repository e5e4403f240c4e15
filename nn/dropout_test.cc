#include "nn/dropout.h"

#include <vector>

#include "autodiff/gradient_check.h"
#include "base/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tensor/random.h"

namespace ctxrl::nn {
namespace {

using autodiff::DVar;
using autodiff::Var;
using tensor::Tensor;

TEST(DropoutTest, ZeroesAboutPAndScalesTheRest) {
  Dropout dropout(0.25);
  Rng rng(1);
  const Tensor y =
      dropout.Forward(Var::Constant(Tensor::Full({200, 100}, 2.0f)), true, rng).value();
  int64_t zeros = 0;
  for (int64_t i = 0; i < y.size(); ++i) {
    if (y[i] == 0.0f) {
      ++zeros;
    } else {
      EXPECT_FLOAT_EQ(y[i], 2.0f / 0.75f);
    }
  }
  // 20 000 draws: the standard deviation of the fraction is ~0.003
  EXPECT_NEAR(static_cast<double>(zeros) / y.size(), 0.25, 0.015);
}

TEST(DropoutTest, EvaluationIsTheIdentityAndDoesNotDraw) {
  Dropout dropout(0.5);
  Rng rng(2);
  const Var x = Var::Constant(Tensor::Full({3, 3}, 1.5f));
  const uint64_t before = rng.counter();
  EXPECT_EQ(dropout.Forward(x, false, rng).value().ToVector(), x.value().ToVector());
  EXPECT_EQ(rng.counter(), before);
}

TEST(DropoutTest, SameStreamSameMask) {
  Dropout dropout(0.5);
  Rng a(3, 1), b(3, 1);
  const Var x = Var::Constant(Tensor::Full({4, 8}, 1.0f));
  EXPECT_EQ(dropout.Forward(x, true, a).value().ToVector(),
            dropout.Forward(x, true, b).value().ToVector());
}

TEST(DropoutTest, GradientMatchesCentralDifferencesForAFixedMask) {
  Rng data(4);
  const Rng mask_stream(5);
  EXPECT_THAT(autodiff::testing::CheckGradient(
                  [mask_stream](const std::vector<DVar>& v) {
                    Rng rng = mask_stream;  // the same mask on every evaluation
                    return DropoutForward(v[0], 0.3, rng);
                  },
                  {tensor::RandomNormal<double>({4, 5}, data)}),
              autodiff::testing::GradientWithin(1e-6, 1e-8));
}

}  // namespace
}  // namespace ctxrl::nn
