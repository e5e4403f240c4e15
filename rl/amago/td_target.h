// File: rl/amago/td_target.h
//
// AMAGO's TD targets for every timestep and discount (Agent._critic_ensemble_to_td_target):
// each ensemble member c gives
//   y_c = reward_multiplier * r + gamma_g * d * Q'_c(s', a'_g)
// (d: the stored discount, 0 at a terminal state, 1 otherwise: truncation bootstraps), and the
// target is the mean (AMAGO-2) or the minimum (AMAGO-1, REDQ's clipped double Q) over a subset
// of members drawn uniformly with replacement for every timestep and discount.
#ifndef CTXRL_RL_AMAGO_TD_TARGET_H_
#define CTXRL_RL_AMAGO_TD_TARGET_H_

#include <cstdint>
#include <vector>

#include "base/rng.h"
#include "rl/amago/amago_config.pb.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {

// For every (row, discount), `num_drawn` member indices in [0, num_critics), drawn uniformly with
// replacement (torch.randint): [rows][num_gammas][num_drawn] flattened in that order.
// REQUIRES: rows >= 0, num_gammas, num_drawn, num_critics >= 1.
std::vector<int> DrawSubsets(int64_t rows, int num_gammas, int num_drawn, int num_critics,
                             Rng& rng);

// The targets [R, G]: next_values [C, R, G] (Q'_c(s', a'_g)), rewards and discounts [R] (any
// shape with R elements), gammas [G], subsets from DrawSubsets(R, G, num_drawn, C).
// REQUIRES: the sizes agree (CHECK-fails naming them); indices in [0, C).
tensor::Tensor EnsembleTdTargets(const tensor::Tensor& next_values, const tensor::Tensor& rewards,
                                 const tensor::Tensor& discounts, const std::vector<double>& gammas,
                                 double reward_multiplier, const std::vector<int>& subsets,
                                 int num_drawn, SubsetReduction reduction);

}  // namespace ctxrl::rl::amago

#endif  // CTXRL_RL_AMAGO_TD_TARGET_H_
