// A consumer checks the gradient of a function of its own against finite differences with
// ctxrl's gradient check (@ctxrl//autodiff:gradient_check): here a smooth absolute value,
// sqrt(x^2 + c^2) - c, composed of ctxrl's ops.
#include <vector>

#include "autodiff/gradient_check.h"
#include "autodiff/ops/ops.h"
#include "autodiff/var.h"
#include "base/rng.h"
#include "gtest/gtest.h"
#include "tensor/random.h"
#include "tensor/tensor.h"

namespace {

using ctxrl::autodiff::DVar;
using ctxrl::autodiff::testing::CheckGradient;
using ctxrl::autodiff::testing::GradientWithin;

// sqrt(x^2 + c^2) - c elementwise: |x| away from 0, smooth at 0.
DVar SmoothAbs(const DVar& x, double c) {
  return ctxrl::autodiff::AddScalar(
      ctxrl::autodiff::Sqrt(ctxrl::autodiff::AddScalar(ctxrl::autodiff::Square(x), c * c)), -c);
}

TEST(SmoothAbsGradientTest, MatchesFiniteDifferences) {
  ctxrl::Rng rng(7);
  const std::vector<ctxrl::tensor::DTensor> inputs = {
      ctxrl::tensor::RandomNormal<double>({5, 3}, rng)};
  EXPECT_THAT(CheckGradient(
                  [](const std::vector<DVar>& v) {
                    return ctxrl::autodiff::Sum(SmoothAbs(v[0], 0.1));
                  },
                  inputs),
              GradientWithin(/*rtol=*/1e-6, /*atol=*/1e-8));
}

}  // namespace
