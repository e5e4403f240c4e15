#include "rl/amago/td_target.h"

#include <algorithm>
#include <vector>

#include "base/rng.h"
#include "gtest/gtest.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {
namespace {

using tensor::Tensor;

// Q'_c for C = 4 members, R = 2 rows, G = 2 discounts: member c's value is distinct everywhere
Tensor NextValues() {
  Tensor q = Tensor::Empty({4, 2, 2});
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 2; ++r) {
      for (int g = 0; g < 2; ++g) q[(c * 2 + r) * 2 + g] = static_cast<float>(10 * (c + 1) + r + g);
    }
  }
  return q;
}

TEST(TdTargetTest, SubsetReductionUsesExactlyTheDrawnMembers) {
  const Tensor q = NextValues();
  const Tensor rewards = Tensor::FromVector({2}, std::vector<float>{1, 0});
  const Tensor discounts = Tensor::FromVector({2}, std::vector<float>{1, 1});
  const std::vector<double> gammas = {0.5, 1.0};
  // (row, discount) -> two members, one subset repeating a member
  const std::vector<int> subsets = {0, 3, /**/ 1, 2, /**/ 2, 2, /**/ 3, 0};
  auto y_c = [&](int c, int r, int g) {
    return 10.0 * rewards[r] + gammas[g] * discounts[r] * q[(c * 2 + r) * 2 + g];
  };
  const Tensor mean = EnsembleTdTargets(q, rewards, discounts, gammas, 10.0, subsets, 2,
                                        SUBSET_REDUCTION_MEAN);
  const Tensor least = EnsembleTdTargets(q, rewards, discounts, gammas, 10.0, subsets, 2,
                                         SUBSET_REDUCTION_MIN);
  for (int r = 0; r < 2; ++r) {
    for (int g = 0; g < 2; ++g) {
      const int a = subsets[(r * 2 + g) * 2], b = subsets[(r * 2 + g) * 2 + 1];
      EXPECT_FLOAT_EQ(mean[r * 2 + g], (y_c(a, r, g) + y_c(b, r, g)) / 2) << r << g;
      EXPECT_FLOAT_EQ(least[r * 2 + g], std::min(y_c(a, r, g), y_c(b, r, g))) << r << g;
    }
  }
  // the repeated member counts alone: (row 1, discount 0) reads member 2 twice
  EXPECT_FLOAT_EQ(mean[2], y_c(2, 1, 0));
  // and a member outside the subset never matters: the full-ensemble min would be member 0's
  EXPECT_FLOAT_EQ(least[3], y_c(0, 1, 1));  // (row 1, discount 1) drew {3, 0}
  EXPECT_GT(least[1], y_c(0, 0, 1));        // (row 0, discount 1) drew {1, 2}, not member 0
}

TEST(TdTargetTest, ATerminalTransitionDropsTheBootstrap) {
  const Tensor q = NextValues();
  const Tensor rewards = Tensor::FromVector({2}, std::vector<float>{0.5, 2});
  const Tensor discounts = Tensor::FromVector({2}, std::vector<float>{0, 1});
  const std::vector<int> subsets = {0, 1, 2, 3, 0, 1, 2, 3};
  const Tensor y = EnsembleTdTargets(q, rewards, discounts, {0.9, 0.99}, 10.0, subsets, 2,
                                     SUBSET_REDUCTION_MEAN);
  EXPECT_FLOAT_EQ(y[0], 5.0f);
  EXPECT_FLOAT_EQ(y[1], 5.0f);
  EXPECT_GT(y[2], 20.0f);
}

TEST(TdTargetTest, DrawnSubsetsAreUniformOverTheEnsembleAndReproducible) {
  Rng a(7), b(7);
  const std::vector<int> first = DrawSubsets(1000, 7, 2, 4, a);
  EXPECT_EQ(first, DrawSubsets(1000, 7, 2, 4, b));
  ASSERT_EQ(first.size(), 14000u);
  std::vector<int> counts(4, 0);
  for (int index : first) {
    ASSERT_GE(index, 0);
    ASSERT_LT(index, 4);
    ++counts[index];
  }
  for (int count : counts) EXPECT_NEAR(count, 3500, 250);
}

}  // namespace
}  // namespace ctxrl::rl::amago
