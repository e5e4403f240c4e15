// File: rl/tanh_gaussian.h
//
// The tanh-squashed Gaussian policy head that SAC and Amago share (docs/methods.md, "SAC"):
//   log_std = min + (max - min) (tanh(raw) + 1) / 2
//   u = mean + exp(log_std) eps, eps ~ N(0, I);  a = tanh(u) scale + bias
//   log pi(a) = sum_j [log N(u_j; mean_j, std_j) - log(scale_j (1 - tanh(u_j)^2) + 1e-6)]
// (the 1e-6 keeps the log finite at |tanh(u)| = 1, as CleanRL).
#ifndef CTXRL_RL_TANH_GAUSSIAN_H_
#define CTXRL_RL_TANH_GAUSSIAN_H_

#include <vector>

#include "autodiff/var.h"

namespace ctxrl::rl {

// log(2 pi) / 2
inline constexpr double kHalfLog2Pi = 0.91893853320467274178;

// log_std = min + (max - min) * (tanh(raw) + 1) / 2, elementwise; any shape.
template <typename T>
autodiff::BasicVar<T> SquashLogStd(const autodiff::BasicVar<T>& raw, double log_std_min,
                                   double log_std_max);

// log N(u; mean, std) elementwise, from z = (u - mean) / std and log std:
// -z^2 / 2 - log(2 pi) / 2 - log std.
template <typename T>
autodiff::BasicVar<T> GaussianLogDensity(const autodiff::BasicVar<T>& z,
                                         const autodiff::BasicVar<T>& log_std);

// A reparameterised tanh-Gaussian sample and its log-density.
struct SquashedGaussianSample {
  autodiff::Var action;    // [B, A], tanh(u) * scale + bias
  autodiff::Var log_prob;  // [B, 1], log pi(action) (density w.r.t. the action, summed over A)
};

// The sample of the file comment. mean, log_std: [B, A]; noise: [B, A] standard-normal draws
// (a constant, or an input of a traced loss); scale, bias: [A] (action bounds (max - min) / 2
// and (max + min) / 2). Gradients flow to mean and log_std.
SquashedGaussianSample SampleSquashedGaussian(const autodiff::Var& mean,
                                              const autodiff::Var& log_std,
                                              const autodiff::Var& noise,
                                              const std::vector<float>& scale,
                                              const std::vector<float>& bias);

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_TANH_GAUSSIAN_H_
