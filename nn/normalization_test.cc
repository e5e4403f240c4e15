#include "nn/normalization.h"

#include <cmath>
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
using autodiff::testing::CheckGradient;
using autodiff::testing::GradientWithin;
using tensor::DTensor;
using tensor::Tensor;

TEST(SimNormTest, EveryGroupIsASimplex) {
  Rng rng(1);
  const Tensor x = tensor::RandomNormal<float>({5, 8}, rng, 0, 3);
  const Tensor y = SimNorm(Var::Constant(x), 4).value();
  ASSERT_EQ(y.shape(), x.shape());
  for (int64_t r = 0; r < 5; ++r) {
    for (int64_t g = 0; g < 2; ++g) {
      double sum = 0;
      for (int64_t j = 0; j < 4; ++j) {
        const float v = y.at(r, g * 4 + j);
        EXPECT_GT(v, 0.0f);
        sum += v;
      }
      EXPECT_NEAR(sum, 1.0, 1e-6);
    }
  }
  // by hand for one group: softmax(0, ln 2, ln 3, ln 4) = (1, 2, 3, 4) / 10
  const Tensor z =
      SimNorm(Var::Constant(Tensor::FromVector(
                  {4}, std::vector<float>{0, std::log(2.f), std::log(3.f), std::log(4.f)})),
              4)
          .value();
  EXPECT_NEAR(z[0], 0.1, 1e-6);
  EXPECT_NEAR(z[3], 0.4, 1e-6);
}

TEST(AvgL1NormTest, OutputHasUnitMeanAbsoluteValue) {
  Rng rng(2);
  const Tensor x = tensor::RandomNormal<float>({6, 32}, rng, 1, 5);
  const Tensor y = AvgL1Norm(Var::Constant(x)).value();
  for (int64_t r = 0; r < 6; ++r) {
    double mean_abs = 0;
    for (int64_t j = 0; j < 32; ++j) mean_abs += std::abs(y.at(r, j)) / 32;
    EXPECT_NEAR(mean_abs, 1.0, 1e-5);
    EXPECT_NEAR(y.at(r, 3) / y.at(r, 7), x.at(r, 3) / x.at(r, 7), 1e-4);  // direction kept
  }
}

TEST(AvgL1NormTest, ZeroInputStaysFiniteThanksToTheFloor) {
  const Tensor y = AvgL1Norm(Var::Constant(Tensor::Zeros({2, 4}))).value();
  EXPECT_EQ(y.array().abs().maxCoeff(), 0.0f);
  const Tensor tiny = AvgL1Norm(Var::Constant(Tensor::Full({1, 2}, 1e-12f))).value();
  EXPECT_NEAR(tiny[0], 1e-4, 1e-9);  // 1e-12 / 1e-8
}

TEST(LayerNormTest, StandardisesEachRowThenAppliesGainAndBias) {
  LayerNorm norm(4);
  const Tensor x = Tensor::FromVector({2, 4}, std::vector<float>{1, 2, 3, 4, -1, -1, 1, 1});
  Tensor y = norm.Forward(Var::Constant(x)).value();
  // row 0: mean 2.5, var 1.25; row 1: mean 0, var 1
  EXPECT_NEAR(y.at(0, 0), -1.5 / std::sqrt(1.25 + 1e-5), 1e-5);
  EXPECT_NEAR(y.at(1, 3), 1.0 / std::sqrt(1.0 + 1e-5), 1e-5);
  norm.parameters().entries()[0].var.value().Fill(2.0f);
  norm.parameters().entries()[1].var.value().Fill(0.5f);
  y = norm.Forward(Var::Constant(x)).value();
  EXPECT_NEAR(y.at(1, 0), 0.5 - 2.0 / std::sqrt(1.0 + 1e-5), 1e-5);
  EXPECT_EQ(norm.parameters().entries()[0].name, "weight");
}

TEST(WindowNormTest, StatisticsRunOverTheTokensOfEachSample) {
  WindowNorm norm(2);
  // sample 0: feature 0 over tokens = (0, 2, 4), feature 1 = (1, 1, 1)
  const Tensor x = Tensor::FromVector({1, 3, 2}, std::vector<float>{0, 1, 2, 1, 4, 1});
  const Tensor y = norm.Forward(Var::Constant(x)).value();
  const double sd = std::sqrt(8.0 / 3.0 + 1e-5);
  EXPECT_NEAR(y[0], -2 / sd, 1e-5);
  EXPECT_NEAR(y[2], 0, 1e-6);
  EXPECT_NEAR(y[4], 2 / sd, 1e-5);
  EXPECT_NEAR(y[1], 0, 1e-6);  // constant feature -> 0
}

TEST(NormalizationTest, GradientsMatchCentralDifferences) {
  Rng rng(3);
  const DTensor x = tensor::RandomNormal<double>({3, 8}, rng);
  const DTensor g = tensor::RandomNormal<double>({8}, rng),
                b = tensor::RandomNormal<double>({8}, rng);
  EXPECT_THAT(CheckGradient([](const std::vector<DVar>& v) { return SimNorm(v[0], 4); }, {x}),
              GradientWithin(1e-6, 1e-8));
  EXPECT_THAT(CheckGradient([](const std::vector<DVar>& v) { return AvgL1Norm(v[0]); }, {x}),
              GradientWithin(1e-6, 1e-8));
  EXPECT_THAT(
      CheckGradient([](const std::vector<DVar>& v) { return LayerNormForward(v[0], v[1], v[2]); },
                    {x, g, b}),
      GradientWithin(1e-5, 1e-7));
  EXPECT_THAT(
      CheckGradient([](const std::vector<DVar>& v) { return WindowNormForward(v[0], v[1], v[2]); },
                    {tensor::RandomNormal<double>({2, 5, 8}, rng), g, b}),
      GradientWithin(1e-5, 1e-7));
  EXPECT_THAT(CheckGradient([](const std::vector<DVar>& v) { return AvgL1Norm(v[0]); },
                            {tensor::RandomNormal<double>({2, 3, 4}, rng)}),
              GradientWithin(1e-6, 1e-8));
}

TEST(NormalizationDeathTest, BadShapesAreNamed) {
  EXPECT_DEATH(SimNorm(Var::Constant(Tensor::Zeros({2, 6})), 4), "group 4.*\\[2, 6\\]");
  EXPECT_DEATH(WindowNorm(3).Forward(Var::Constant(Tensor::Zeros({2, 3}))), "\\[2, 3\\]");
}

}  // namespace
}  // namespace ctxrl::nn
