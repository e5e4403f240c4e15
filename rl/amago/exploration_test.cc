#include "rl/amago/exploration.h"

#include <cmath>
#include <vector>

#include "base/rng.h"
#include "gtest/gtest.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {
namespace {

using tensor::Tensor;

TEST(ExplorationTest, CeilingAnnealsLinearlyFromStartToEnd) {
  const EpsilonGreedy greedy(AmagoConfig(), Rng(1));
  EXPECT_DOUBLE_EQ(greedy.Ceiling(0), 1.0);
  EXPECT_NEAR(greedy.Ceiling(500000), 0.525, 1e-12);
  EXPECT_NEAR(greedy.Ceiling(200000), 0.81, 1e-12);  // where a 200k-step run ends
  EXPECT_NEAR(greedy.Ceiling(1000000), 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(greedy.Ceiling(5000000), 0.05);
}

TEST(ExplorationTest, MultipliersAreRedrawnExactlyAtEpisodeStarts) {
  EpsilonGreedy greedy(AmagoConfig(), Rng(2));
  Tensor actions = Tensor::Zeros({3, 2});
  greedy.Apply({0, 0, 0}, actions);  // the first call draws every multiplier
  const std::vector<double> first = greedy.multipliers();
  for (double m : first) {
    EXPECT_GE(m, 0.0);
    EXPECT_LT(m, 1.0);
  }
  greedy.Apply({0, 1, 0}, actions);
  EXPECT_EQ(greedy.multipliers()[0], first[0]);
  EXPECT_NE(greedy.multipliers()[1], first[1]);
  EXPECT_EQ(greedy.multipliers()[2], first[2]);
  EXPECT_EQ(greedy.step(), 2);
}

TEST(ExplorationTest, NoiseScalesWithEachInstancesEpsilonAndStaysInBounds) {
  AmagoConfig config;
  config.set_randomize_eps(false);  // m = 1: eps is the ceiling
  config.set_eps_start(0.3);
  config.set_eps_end(0.3);
  EpsilonGreedy greedy(config, Rng(3));
  double sum = 0.0, square = 0.0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    Tensor actions = Tensor::Full({1, 1}, 0.0f);
    greedy.Apply({0}, actions);
    sum += actions[0];
    square += actions[0] * actions[0];
  }
  EXPECT_NEAR(sum / n, 0.0, 0.02);
  EXPECT_NEAR(std::sqrt(square / n), 0.3, 0.02);
  Tensor edge = Tensor::Full({1, 4}, 0.999f);
  greedy.Apply({0}, edge);
  for (int j = 0; j < 4; ++j) EXPECT_LE(edge[j], 1.0f);
}

}  // namespace
}  // namespace ctxrl::rl::amago
