// File: rl/amago/input_norm.h
//
// AMAGO's InputNorm (amago/nets/utils.py) on the timestep encoder's input [observation,
// previous reward, previous action]: running per-feature statistics, updated on training
// batches only (before that batch is normalised) and frozen while acting.
//   update:    t += 1;  beta_t = beta / (1 - (1 - beta)^t)      (t starts at 1: beta_t ~ 0.5)
//              mu <- (1 - beta_t) mu + beta_t mean(x);  nu <- (1 - beta_t) nu + beta_t mean(x^2)
//   normalise: sigma = clamp(sqrt(nu - mu^2 + 1e-5), 1e-3, 1e6)   (NaN -> 1e-3)
//              out = clamp((x - mu) / sigma, -1e4, 1e4), or x - mu where sigma <= 0.01
// Means run over the rows a mask admits (AMAGO excludes its padding); mu starts at 0, nu at 1.
#ifndef CTXRL_RL_AMAGO_INPUT_NORM_H_
#define CTXRL_RL_AMAGO_INPUT_NORM_H_

#include <cstdint>

#include "nn/parameter_set.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {

class InputNorm {
 public:
  // REQUIRES: dim >= 1, 0 < beta < 1.
  InputNorm(int64_t dim, double beta);

  // One statistics update from the rows of x [..., dim] whose entry in `row_mask` (one value per
  // row, x.size() / dim of them; null: every row) is non-zero. No rows: no update.
  void Update(const tensor::Tensor& x, const tensor::Tensor* row_mask = nullptr);
  // x [..., dim] normalised with the current statistics (a new tensor).
  tensor::Tensor Normalize(const tensor::Tensor& x) const;

  int64_t dim() const { return dim_; }
  const tensor::Tensor& mean() const { return mu_.value(); }           // [dim]
  const tensor::Tensor& second_moment() const { return nu_.value(); }  // [dim]
  // "mu", "nu", "t" (values only, never trained), for checkpoints.
  const nn::ParameterSet& state() const { return state_; }

 private:
  int64_t dim_;
  double beta_;
  nn::ParameterSet state_;
  autodiff::Var mu_, nu_, t_;
};

}  // namespace ctxrl::rl::amago

#endif  // CTXRL_RL_AMAGO_INPUT_NORM_H_
