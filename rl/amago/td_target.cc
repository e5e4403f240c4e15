#include "rl/amago/td_target.h"

#include <algorithm>
#include <limits>

#include "base/check.h"

namespace ctxrl::rl::amago {

std::vector<int> DrawSubsets(int64_t rows, int num_gammas, int num_drawn, int num_critics,
                             Rng& rng) {
  CTXRL_CHECK(rows >= 0 && num_gammas >= 1 && num_drawn >= 1 && num_critics >= 1)
      << "DrawSubsets(" << rows << ", " << num_gammas << ", " << num_drawn << ", " << num_critics
      << ")";
  std::vector<int> subsets(static_cast<size_t>(rows * num_gammas * num_drawn));
  for (int& index : subsets) index = static_cast<int>(rng.UniformInt(num_critics));
  return subsets;
}

tensor::Tensor EnsembleTdTargets(const tensor::Tensor& next_values, const tensor::Tensor& rewards,
                                 const tensor::Tensor& discounts, const std::vector<double>& gammas,
                                 double reward_multiplier, const std::vector<int>& subsets,
                                 int num_drawn, SubsetReduction reduction) {
  CTXRL_CHECK_EQ(next_values.rank(), 3) << "next values " << next_values.ShapeString();
  const int64_t c = next_values.dim(0), r = next_values.dim(1), g = next_values.dim(2);
  CTXRL_CHECK(rewards.size() == r && discounts.size() == r &&
              static_cast<int64_t>(gammas.size()) == g &&
              static_cast<int64_t>(subsets.size()) == r * g * num_drawn)
      << "TD targets: next values " << next_values.ShapeString() << ", rewards "
      << rewards.ShapeString() << ", discounts " << discounts.ShapeString() << ", "
      << gammas.size() << " gammas, " << subsets.size() << " subset indices of " << num_drawn;
  tensor::Tensor y = tensor::Tensor::Empty({r, g});
  for (int64_t i = 0; i < r; ++i) {
    const double reward = reward_multiplier * rewards[i];
    for (int64_t j = 0; j < g; ++j) {
      const double bootstrap = gammas[static_cast<size_t>(j)] * discounts[i];
      double sum = 0.0, least = std::numeric_limits<double>::infinity();
      for (int k = 0; k < num_drawn; ++k) {
        const int member = subsets[static_cast<size_t>((i * g + j) * num_drawn + k)];
        CTXRL_CHECK(member >= 0 && member < c) << "subset index " << member << " of " << c;
        const double target = reward + bootstrap * next_values[(member * r + i) * g + j];
        sum += target;
        least = std::min(least, target);
      }
      y[i * g + j] =
          static_cast<float>(reduction == SUBSET_REDUCTION_MIN ? least : sum / num_drawn);
    }
  }
  return y;
}

}  // namespace ctxrl::rl::amago
