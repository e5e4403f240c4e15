#include "rl/amago/popart.h"

#include <cmath>
#include <vector>

#include "base/rng.h"
#include "gtest/gtest.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {
namespace {

using tensor::Tensor;

TEST(PopArtTest, StartsAsAmagosLayer) {
  const PopArt popart(3, 5e-4, 100.0);
  for (int g = 0; g < 3; ++g) {
    EXPECT_EQ(popart.mu(g), 0.0);
    EXPECT_NEAR(popart.sigma(g), 10.0, 1e-9);  // sqrt(init_nu)
    EXPECT_EQ(popart.w(g), 1.0);
    EXPECT_EQ(popart.b(g), 0.0);
  }
}

TEST(PopArtTest, PreservesUnnormalisedOutputsWhenStatisticsChange) {
  PopArt popart(2, 5e-4, 100.0);
  Rng rng(1);
  const std::vector<double> outputs = {-3.0, -0.5, 0.0, 0.7, 2.5};  // raw critic outputs
  for (int round = 0; round < 50; ++round) {
    std::vector<std::vector<double>> before(2);
    for (int g = 0; g < 2; ++g) {
      for (double q : outputs) before[g].push_back(popart.Unnormalized(q, g));
    }
    // targets on very different scales per discount, drifting between rounds
    Tensor targets = Tensor::Empty({64, 2});
    for (int i = 0; i < 64; ++i) {
      targets[2 * i] = static_cast<float>(500.0 + 40.0 * round + 80.0 * rng.Normal());
      targets[2 * i + 1] = static_cast<float>(-3.0 + 0.5 * rng.Normal());
    }
    const double sigma_before = popart.sigma(0);
    popart.Update(targets);
    if (round == 0) {
      EXPECT_GT(std::fabs(popart.sigma(0) - sigma_before), 1.0);
    }
    for (int g = 0; g < 2; ++g) {
      for (size_t k = 0; k < outputs.size(); ++k) {
        const double after = popart.Unnormalized(outputs[k], g);
        EXPECT_NEAR(after, before[g][k], 1e-4 * std::max(1.0, std::fabs(before[g][k])))
            << "round " << round << " discount " << g << " output " << outputs[k];
      }
    }
  }
  // and the statistics did track the targets
  EXPECT_GT(popart.mu(0), 500.0);
  EXPECT_NEAR(popart.mu(1), -3.0, 0.5);
}

TEST(PopArtTest, NormalisedTargetsOfConvergedStatisticsAreStandard) {
  PopArt popart(1, 5e-4, 100.0);
  Rng rng(2);
  for (int step = 0; step < 3000; ++step) {
    Tensor targets = Tensor::Empty({32, 1});
    for (int i = 0; i < 32; ++i) targets[i] = static_cast<float>(50.0 + 10.0 * rng.Normal());
    popart.Update(targets);
  }
  EXPECT_NEAR(popart.mu(0), 50.0, 1.0);
  EXPECT_NEAR(popart.sigma(0), 10.0, 1.0);
  EXPECT_NEAR(popart.NormalizeValue(60.0, 0), 1.0, 0.15);
}

TEST(PopArtTest, MaskedRowsDoNotCount) {
  PopArt a(1, 5e-4, 1.0), b(1, 5e-4, 1.0);
  const Tensor with_garbage = Tensor::FromVector({3, 1}, std::vector<float>{1, 2, 1e6});
  const Tensor mask = Tensor::FromVector({3}, std::vector<float>{1, 1, 0});
  const Tensor clean = Tensor::FromVector({2, 1}, std::vector<float>{1, 2});
  a.Update(with_garbage, &mask);
  b.Update(clean);
  EXPECT_EQ(a.mu(0), b.mu(0));
  EXPECT_EQ(a.sigma(0), b.sigma(0));
}

}  // namespace
}  // namespace ctxrl::rl::amago
