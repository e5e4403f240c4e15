#include "nn/grad_clip.h"

#include <cmath>

#include "base/check.h"

namespace ctxrl::nn {

double GradientNorm(const std::vector<autodiff::Var>& parameters) {
  double sum = 0.0;
  for (const autodiff::Var& p : parameters) {
    const tensor::Tensor& g = p.grad();
    if (!g.defined()) continue;
    sum += g.array().template cast<double>().square().sum();
  }
  return std::sqrt(sum);
}

double ClipGradientNorm(const std::vector<autodiff::Var>& parameters, double max_norm) {
  CTXRL_CHECK_GT(max_norm, 0.0) << "ClipGradientNorm";
  const double norm = GradientNorm(parameters);
  // torch's coefficient, with its 1e-6 guard against division by ~0
  const double coefficient = max_norm / (norm + 1e-6);
  if (!std::isfinite(norm) || coefficient >= 1.0) return norm;
  const float c = static_cast<float>(coefficient);
  for (const autodiff::Var& p : parameters) {
    if (p.grad().defined()) p.grad().array() *= c;
  }
  return norm;
}

double ClipGradientNorm(const ParameterSet& parameters, double max_norm) {
  return ClipGradientNorm(parameters.vars(), max_norm);
}

}  // namespace ctxrl::nn
