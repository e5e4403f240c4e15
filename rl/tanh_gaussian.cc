#include "rl/tanh_gaussian.h"

#include <cstdint>

#include "autodiff/ops/ops.h"
#include "base/check.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {

using autodiff::BasicVar;
using autodiff::Var;

template <typename T>
BasicVar<T> SquashLogStd(const BasicVar<T>& raw, double log_std_min, double log_std_max) {
  const double half_range = 0.5 * (log_std_max - log_std_min);
  return autodiff::AddScalar(autodiff::MulScalar(autodiff::Tanh(raw), half_range),
                             log_std_min + half_range);
}

template <typename T>
BasicVar<T> GaussianLogDensity(const BasicVar<T>& z, const BasicVar<T>& log_std) {
  return autodiff::AddScalar(autodiff::MulScalar(autodiff::Square(z), -0.5), -kHalfLog2Pi) -
         log_std;
}

template BasicVar<float> SquashLogStd(const BasicVar<float>&, double, double);
template BasicVar<double> SquashLogStd(const BasicVar<double>&, double, double);
template BasicVar<float> GaussianLogDensity(const BasicVar<float>&, const BasicVar<float>&);
template BasicVar<double> GaussianLogDensity(const BasicVar<double>&, const BasicVar<double>&);

SquashedGaussianSample SampleSquashedGaussian(const Var& mean, const Var& log_std, const Var& noise,
                                              const std::vector<float>& scale,
                                              const std::vector<float>& bias) {
  CTXRL_CHECK(mean.shape() == log_std.shape() && mean.shape() == noise.shape())
      << "SampleSquashedGaussian: mean " << mean.ShapeString() << " log_std "
      << log_std.ShapeString() << " noise " << noise.ShapeString();
  const int64_t a = mean.dim(1);
  CTXRL_CHECK(static_cast<int64_t>(scale.size()) == a && static_cast<int64_t>(bias.size()) == a)
      << "action scale/bias sizes " << scale.size() << "/" << bias.size() << " for A = " << a;
  bool unit = true;
  for (int64_t j = 0; j < a; ++j) unit = unit && scale[j] == 1.0f && bias[j] == 0.0f;

  // reparameterisation: u = mean + std * eps, so that z = (u - mean) / std is eps itself
  const Var u = mean + autodiff::Exp(log_std) * noise;
  const Var y = autodiff::Tanh(u);
  const Var log_normal = GaussianLogDensity(noise, log_std);
  // change of variables a = tanh(u) * scale + bias: |da/du| = scale (1 - tanh(u)^2)
  Var one_minus_y2 = autodiff::AddScalar(autodiff::Neg(autodiff::Square(y)), 1.0);
  SquashedGaussianSample sample;
  if (unit) {
    sample.action = y;
  } else {
    const Var s = Var::Constant(tensor::Tensor::FromVector({a}, scale));
    const Var b = Var::Constant(tensor::Tensor::FromVector({a}, bias));
    sample.action = y * s + b;
    one_minus_y2 = one_minus_y2 * s;
  }
  const Var log_jacobian = autodiff::Log(autodiff::AddScalar(one_minus_y2, 1e-6));
  sample.log_prob = autodiff::Sum(log_normal - log_jacobian, 1, /*keep_dims=*/true);
  return sample;
}

}  // namespace ctxrl::rl
