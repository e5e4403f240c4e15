#include "nn/linear.h"

#include <cmath>
#include <vector>

#include "autodiff/gradient_check.h"
#include "autodiff/ops/ops.h"
#include "base/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tensor/random.h"

namespace ctxrl::nn {
namespace {

using autodiff::DVar;
using autodiff::Var;
using autodiff::testing::CheckGradient;
using autodiff::testing::GradientWithin;
using tensor::DTensor;
using tensor::Tensor;

TEST(LinearTest, ComputesXTimesWeightTransposedPlusBias) {
  Rng rng(1);
  Linear layer(3, 2, /*bias=*/true, rng);
  layer.weight().value().CopyFrom(
      Tensor::FromVector({2, 3}, std::vector<float>{1, 2, 3, -1, 0, 4}));
  layer.bias().value().CopyFrom(Tensor::FromVector({2}, std::vector<float>{0.5f, -2}));
  const Var x = Var::Constant(Tensor::FromVector({2, 3}, std::vector<float>{1, 1, 1, 2, -1, 0.5f}));
  const Tensor y = layer.Forward(x).value();
  ASSERT_EQ(y.shape(), tensor::Shape({2, 2}));
  // by hand: row 0 = (1+2+3+0.5, -1+0+4-2), row 1 = (2-2+1.5+0.5, -2+0+2-2)
  EXPECT_FLOAT_EQ(y.at(0, 0), 6.5f);
  EXPECT_FLOAT_EQ(y.at(0, 1), 1.0f);
  EXPECT_FLOAT_EQ(y.at(1, 0), 2.0f);
  EXPECT_FLOAT_EQ(y.at(1, 1), -2.0f);
}

TEST(LinearTest, RegistersPyTorchLayoutParametersWithFanInBounds) {
  Rng rng(2);
  Linear layer(64, 300, /*bias=*/true, rng);
  ASSERT_EQ(layer.parameters().size(), 2);
  EXPECT_EQ(layer.parameters().entries()[0].name, "weight");
  EXPECT_EQ(layer.parameters().entries()[1].name, "bias");
  EXPECT_EQ(layer.weight().shape(), tensor::Shape({300, 64}));
  EXPECT_EQ(layer.bias().shape(), tensor::Shape({300}));
  EXPECT_EQ(layer.parameters().NumElements(), 300 * 64 + 300);
  const float bound = 1.0f / 8.0f;  // 1/sqrt(64)
  const Tensor w = layer.weight().value();
  EXPECT_LE(w.array().abs().maxCoeff(), bound);
  EXPECT_GT(w.array().abs().maxCoeff(), 0.95f * bound);  // fills the range
  EXPECT_LE(layer.bias().value().array().abs().maxCoeff(), bound);
}

TEST(LinearTest, WithoutBiasHasOnlyAWeight) {
  Rng rng(3);
  Linear layer(4, 5, /*bias=*/false, rng);
  EXPECT_EQ(layer.parameters().size(), 1);
  EXPECT_FALSE(layer.bias().defined());
  const Tensor y = layer.Forward(Var::Constant(Tensor::Zeros({7, 4}))).value();
  EXPECT_EQ(y.array().abs().maxCoeff(), 0.0f);
}

TEST(LinearTest, AppliesToEveryTokenOfARankThreeInput) {
  Rng rng(4);
  Linear layer(3, 2, /*bias=*/true, rng);
  const Tensor x = tensor::RandomNormal<float>({2, 5, 3}, rng);
  const Tensor y = layer.Forward(Var::Constant(x)).value();
  ASSERT_EQ(y.shape(), tensor::Shape({2, 5, 2}));
  const Tensor w = layer.weight().value(), b = layer.bias().value();
  for (int64_t t = 0; t < 10; ++t) {
    for (int64_t o = 0; o < 2; ++o) {
      double expected = b[o];
      for (int64_t i = 0; i < 3; ++i) expected += double{w.at(o, i)} * x[t * 3 + i];
      EXPECT_NEAR(y[t * 2 + o], expected, 1e-5);
    }
  }
}

TEST(LinearTest, SameSeedGivesSameInitialisation) {
  Rng a(9), b(9);
  Linear x(5, 6, true, a), y(5, 6, true, b);
  EXPECT_EQ(x.weight().value().ToVector(), y.weight().value().ToVector());
  EXPECT_EQ(x.bias().value().ToVector(), y.bias().value().ToVector());
}

TEST(LinearTest, GradientMatchesCentralDifferences) {
  Rng rng(5);
  EXPECT_THAT(
      CheckGradient(
          [](const std::vector<DVar>& v) { return LinearForward(v[0], v[1], v[2]); },
          {tensor::RandomNormal<double>({4, 3}, rng), tensor::RandomNormal<double>({5, 3}, rng),
           tensor::RandomNormal<double>({5}, rng)}),
      GradientWithin(1e-6, 1e-8));
}

TEST(LinearTest, GradientMatchesCentralDifferencesForTokensWithoutBias) {
  Rng rng(6);
  EXPECT_THAT(
      CheckGradient([](const std::vector<DVar>& v) { return LinearForward(v[0], v[1], DVar()); },
                    {tensor::RandomNormal<double>({2, 3, 4}, rng),
                     tensor::RandomNormal<double>({2, 4}, rng)}),
      GradientWithin(1e-6, 1e-8));
}

TEST(LinearDeathTest, WrongInputWidthNamesTheShapes) {
  Rng rng(7);
  Linear layer(3, 2, true, rng);
  EXPECT_DEATH(layer.Forward(Var::Constant(Tensor::Zeros({4, 5}))), "\\[4, 5\\].*\\[2, 3\\]");
}

}  // namespace
}  // namespace ctxrl::nn
