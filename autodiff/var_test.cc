#include "autodiff/var.h"

#include "autodiff/ops/ops.h"
#include "base/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tensor/random.h"

namespace ctxrl::autodiff {
namespace {

using tensor::Shape;
using tensor::Tensor;
using ::testing::ElementsAre;

TEST(VarTest, GradientsAccumulateAcrossUsesAndCalls) {
  Var x = Var::Parameter(Tensor::FromVector({2}, std::vector<float>{1, 2}));
  // d/dx sum(x*x + 3x) = 2x + 3
  Sum(x * x + x * 3.0).Backward();
  EXPECT_THAT(x.grad().ToVector(), ElementsAre(5, 7));
  Sum(x).Backward();  // accumulates into the existing gradient
  EXPECT_THAT(x.grad().ToVector(), ElementsAre(6, 8));
  x.ZeroGrad();
  EXPECT_FALSE(x.grad().defined());
}

TEST(VarTest, RecordsNoGraphWithoutGradientOrUnderNoGrad) {
  Var c = Var::Constant(Tensor::Zeros({2, 2}));
  EXPECT_FALSE(Tanh(c).requires_grad());
  Var p = Var::Parameter(Tensor::Zeros({2, 2}));
  EXPECT_TRUE(Tanh(p).requires_grad());
  {
    NoGradScope no_grad;
    EXPECT_FALSE(GradEnabled());
    EXPECT_FALSE(Tanh(p).requires_grad());
  }
  EXPECT_TRUE(GradEnabled());
}

TEST(VarTest, DetachStopsTheGradient) {
  Var x = Var::Parameter(Tensor::FromVector({1}, std::vector<float>{3}));
  Var y = x * x;
  Sum(y + Detach(y) * x).Backward();  // d/dx (x² + const·x) = 2x + x² = 6 + 9
  EXPECT_FLOAT_EQ(x.grad()[0], 15.0f);
}

TEST(VarTest, DeepChainsDoNotOverflowTheStack) {
  Var x = Var::Parameter(Tensor::FromVector({1}, std::vector<float>{1}));
  Var y = x;
  for (int i = 0; i < 200000; ++i) y = y * 1.0;
  Sum(y).Backward();
  EXPECT_FLOAT_EQ(x.grad()[0], 1.0f);
}

TEST(VarTest, RetainGraphAllowsASecondBackward) {
  Var x = Var::Parameter(Tensor::FromVector({1}, std::vector<float>{2}));
  Var y = Sum(Square(x));
  y.Backward(/*retain_graph=*/true);
  y.Backward();
  EXPECT_FLOAT_EQ(x.grad()[0], 8.0f);
}

TEST(VarTest, BackwardWithSeedOnNonScalar) {
  Var x = Var::Parameter(Tensor::FromVector({2}, std::vector<float>{1, 2}));
  Var y = x * 2.0;
  y.Backward(Tensor::FromVector({2}, std::vector<float>{1, 10}));
  EXPECT_THAT(x.grad().ToVector(), ElementsAre(2, 20));
}

TEST(VarDeathTest, ClearErrorsForMisuse) {
  Var x = Var::Parameter(Tensor::Zeros({2, 3}));
  EXPECT_DEATH(Tanh(x).Backward(),
               "Backward\\(\\) without a seed gradient needs a scalar, but the Var has shape "
               "\\[2, 3\\]");
  Var y = Sum(Tanh(x));
  y.Backward();
  EXPECT_DEATH(y.Backward(), "already freed");
  Var a = Var::Parameter(Tensor::Zeros({2, 3})), b = Var::Parameter(Tensor::Zeros({4, 5}));
  EXPECT_DEATH(MatMul(a, b), "a \\[2, 3\\] b \\[4, 5\\]");
  EXPECT_DEATH(Add(a, b), "Add: shapes \\[2, 3\\] and \\[4, 5\\] do not broadcast");
}

TEST(VarTest, GraphIsFreedAfterBackward) {
  Var x = Var::Parameter(Tensor::Zeros({4, 4}));
  Var h = Tanh(x);
  Var loss = Sum(h);
  loss.Backward();
  EXPECT_TRUE(loss.node()->inputs.empty());
  EXPECT_TRUE(h.node()->inputs.empty());
  EXPECT_FALSE(h.grad().defined());  // intermediate gradients are not kept
  EXPECT_TRUE(x.grad().defined());
}

}  // namespace
}  // namespace ctxrl::autodiff
