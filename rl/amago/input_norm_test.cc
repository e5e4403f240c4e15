#include "rl/amago/input_norm.h"

#include <cmath>
#include <vector>

#include "gtest/gtest.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {
namespace {

using tensor::Tensor;

TEST(InputNormTest, FirstUpdateMovesHalfWayAsAmagosStepSize) {
  InputNorm norm(2, 1e-4);
  const Tensor x = Tensor::FromVector({2, 2}, std::vector<float>{1, 10, 3, 30});
  norm.Update(x);
  // t = 2: beta_t = beta / (1 - (1 - beta)^2) = 1 / (2 - beta)
  const double beta_t = 1.0 / (2.0 - 1e-4);
  EXPECT_NEAR(norm.mean()[0], beta_t * 2.0, 1e-6);
  EXPECT_NEAR(norm.mean()[1], beta_t * 20.0, 1e-5);
  EXPECT_NEAR(norm.second_moment()[0], (1 - beta_t) * 1.0 + beta_t * 5.0, 1e-5);
}

TEST(InputNormTest, ConvergedStatisticsStandardiseAndMaskedRowsDoNotCount) {
  InputNorm norm(3, 1e-4);
  // feature 0 ~ {4, 8} (mean 6, std 2); feature 1 always 0, so sigma shrinks to its floor and
  // inputs are only centred; feature 2 ~ {-1, 1}; the masked third row must not count
  const Tensor x =
      Tensor::FromVector({3, 3}, std::vector<float>{4, 0, -1, 8, 0, 1, 1000, -1000, 1000});
  const Tensor mask = Tensor::FromVector({3}, std::vector<float>{1, 1, 0});
  // the initial statistics keep a weight 1 / t: after 12 000 updates sigma_1 < 0.01
  for (int i = 0; i < 12000; ++i) norm.Update(x, &mask);
  EXPECT_NEAR(norm.mean()[0], 6.0, 1e-3);
  EXPECT_NEAR(norm.mean()[1], 0.0, 1e-6);
  const Tensor y = norm.Normalize(
      Tensor::FromVector({2, 3}, std::vector<float>{4, 0.5f, -1, 8, -0.25f, 1}));
  EXPECT_NEAR(y[0], -1.0, 1e-3);
  EXPECT_NEAR(y[3], 1.0, 1e-3);
  EXPECT_NEAR(y[1], 0.5, 1e-6);    // x - mu where sigma <= 0.01
  EXPECT_NEAR(y[4], -0.25, 1e-6);
  EXPECT_NEAR(y[2], -1.0, 1e-3);
  EXPECT_NEAR(y[5], 1.0, 1e-3);
}

TEST(InputNormTest, NormaliseAloneChangesNoStatistic) {
  InputNorm norm(1, 1e-4);
  const Tensor x = Tensor::FromVector({1, 1}, std::vector<float>{3});
  const Tensor before = norm.mean().Clone();
  const Tensor y = norm.Normalize(x);
  EXPECT_EQ(norm.mean()[0], before[0]);
  // mu 0, nu 1: sigma = sqrt(1 + 1e-5)
  EXPECT_NEAR(y[0], 3.0 / std::sqrt(1.0 + 1e-5), 1e-6);
}

}  // namespace
}  // namespace ctxrl::rl::amago
