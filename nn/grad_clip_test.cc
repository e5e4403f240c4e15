#include "nn/grad_clip.h"

#include <cmath>
#include <limits>
#include <vector>

#include "autodiff/ops/ops.h"
#include "gtest/gtest.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {
namespace {

using autodiff::Var;
using tensor::Tensor;

// Gives p the gradient `g` (through loss = sum(p ⊙ g)).
void SetGradient(const Var& p, const std::vector<float>& g) {
  autodiff::Sum(p * Var::Constant(Tensor::FromVector(p.shape(), g))).Backward();
}

TEST(GradClipTest, ScalesToMaxNormAndReturnsTheNormBefore) {
  Var a = Var::Parameter(Tensor::Zeros({2})), b = Var::Parameter(Tensor::Zeros({1}));
  SetGradient(a, {3, 0});
  SetGradient(b, {4});  // global norm 5
  const double norm = ClipGradientNorm({a, b}, 1.0);
  EXPECT_NEAR(norm, 5.0, 1e-6);
  const double c = 1.0 / (5.0 + 1e-6);
  EXPECT_NEAR(a.grad()[0], 3 * c, 1e-6);
  EXPECT_NEAR(b.grad()[0], 4 * c, 1e-6);
  EXPECT_NEAR(GradientNorm({a, b}), 1.0, 1e-5);
}

TEST(GradClipTest, LeavesSmallGradientsAndMissingGradientsAlone) {
  Var a = Var::Parameter(Tensor::Zeros({2})), unused = Var::Parameter(Tensor::Zeros({3}));
  SetGradient(a, {0.3f, -0.4f});
  ParameterSet set;
  set.Add("unused", Tensor::Zeros({1}));
  EXPECT_NEAR(ClipGradientNorm({a, unused}, 1.0), 0.5, 1e-6);
  EXPECT_FLOAT_EQ(a.grad()[1], -0.4f);
  EXPECT_FALSE(unused.grad().defined());
  EXPECT_EQ(ClipGradientNorm(set, 1.0), 0.0);
}

TEST(GradClipTest, NonFiniteNormIsReportedAndNothingIsScaled) {
  Var a = Var::Parameter(Tensor::Zeros({2}));
  SetGradient(a, {std::numeric_limits<float>::infinity(), 1.0f});
  EXPECT_TRUE(std::isinf(ClipGradientNorm({a}, 1.0)));
  EXPECT_EQ(a.grad()[1], 1.0f);
}

}  // namespace
}  // namespace ctxrl::nn
