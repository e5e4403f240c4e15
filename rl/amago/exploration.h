// File: rl/amago/exploration.h
//
// AMAGO's default exploration (amago/envs/exploration.py EpsilonGreedy, continuous actions),
// applied to the training env's actions in the normalised space [-1, 1]:
//   a <- clip(a + eps_i * N(0, I), -1, 1),
//   eps_i = m_i * max(start - (start - end) * step / anneal_steps, end)
// where step counts vector steps of acting (AMAGO's already-vectorised envs) and m_i ~ U[0, 1)
// is env instance i's multiplier, redrawn whenever its episode starts (1 without
// randomize_eps). Evaluation acts without it.
#ifndef CTXRL_RL_AMAGO_EXPLORATION_H_
#define CTXRL_RL_AMAGO_EXPLORATION_H_

#include <cstdint>
#include <vector>

#include "base/rng.h"
#include "rl/amago/amago_config.pb.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {

class EpsilonGreedy {
 public:
  // Schedule fields from `config` (validated); draws from `rng`.
  EpsilonGreedy(const AmagoConfig& config, Rng rng);

  // The schedule's ceiling max(start - (start - end) step / anneal_steps, end) at `step`.
  double Ceiling(int64_t step) const;
  // One vector step: redraws m_i for every instance i with starts[i] (all of them on the first
  // call, or when the instance count changes), perturbs actions [N, A] in place and advances
  // the step. REQUIRES: starts.size() == N.
  void Apply(const std::vector<char>& starts, tensor::Tensor& actions);

  int64_t step() const { return step_; }
  const std::vector<double>& multipliers() const { return multipliers_; }
  // The whole state, for checkpoints: the stream, the step and the current multipliers.
  Rng* mutable_rng() { return &rng_; }
  int64_t* mutable_step() { return &step_; }
  std::vector<double>* mutable_multipliers() { return &multipliers_; }

 private:
  double start_, end_;
  int64_t anneal_steps_;
  bool randomize_;
  Rng rng_;
  int64_t step_ = 0;
  std::vector<double> multipliers_;  // [N]
};

}  // namespace ctxrl::rl::amago

#endif  // CTXRL_RL_AMAGO_EXPLORATION_H_
