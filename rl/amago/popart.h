// File: rl/amago/popart.h
//
// AMAGO's PopArtLayer (amago/nets/actor_critic.py; van Hasselt et al. 2016), one set of
// statistics per discount g: a scalar critic's raw output q is read through the affine map
//   normalised(q) = w_g q + b_g,     unnormalised(q) = sigma_g (w_g q + b_g) + mu_g,
// and every statistics update rescales w, b so that unnormalised(q) is unchanged for every q
// ("preserving outputs precisely"):
//   t += 1; beta_t = beta / (1 - (1 - beta)^t)
//   mu <- (1 - beta_t) mu + beta_t mean(y);  nu <- (1 - beta_t) nu + beta_t mean(y^2)
//   w <- w sigma_old / sigma;  b <- (sigma_old b + mu_old - mu) / sigma
//   sigma = clamp(sqrt(clamp(nu - mu^2, 1e-4, 1e8)), 1e-4, 1e6)
// with y the batch's TD targets (raw units). mu starts at 0, nu at init_nu, w at 1, b at 0.
// w and b are statistics, not trained parameters (buffers in AMAGO).
#ifndef CTXRL_RL_AMAGO_POPART_H_
#define CTXRL_RL_AMAGO_POPART_H_

#include "nn/parameter_set.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {

class PopArt {
 public:
  // REQUIRES: num_gammas >= 1, 0 < beta < 1, init_nu > 0.
  PopArt(int num_gammas, double beta, double init_nu);

  // One update from values [rows, G] over the rows whose row_mask entry [rows] is non-zero
  // (null: all). No rows: no update.
  void Update(const tensor::Tensor& values, const tensor::Tensor* row_mask = nullptr);

  int num_gammas() const { return g_; }
  double mu(int g) const { return mu_.value()[g]; }
  double sigma(int g) const;
  double w(int g) const { return w_.value()[g]; }
  double b(int g) const { return b_.value()[g]; }
  // (y - mu_g) / sigma_g
  double NormalizeValue(double y, int g) const { return (y - mu(g)) / sigma(g); }
  // w_g q + b_g and sigma_g (w_g q + b_g) + mu_g
  double Normalized(double q, int g) const { return w(g) * q + b(g); }
  double Unnormalized(double q, int g) const { return sigma(g) * Normalized(q, g) + mu(g); }
  // w and b as [G, 1] tensors (graph inputs of the scalar critic loss).
  const tensor::Tensor& w_column() const { return w_.value(); }
  const tensor::Tensor& b_column() const { return b_.value(); }
  // "mu", "nu", "w", "b", "t", for checkpoints.
  const nn::ParameterSet& state() const { return state_; }

 private:
  int g_;
  double beta_;
  nn::ParameterSet state_;
  autodiff::Var mu_, nu_, w_, b_, t_;  // [G, 1] each
};

}  // namespace ctxrl::rl::amago

#endif  // CTXRL_RL_AMAGO_POPART_H_
