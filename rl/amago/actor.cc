#include "rl/amago/actor.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "autodiff/ops/ops.h"
#include "base/check.h"
#include "rl/amago/amago_config.h"
#include "rl/tanh_gaussian.h"

namespace ctxrl::rl::amago {
template <typename T>
GaussianHeads<T> SplitGaussianHeads(const autodiff::BasicVar<T>& raw, int64_t num_gammas,
                                    int64_t action_dim, double log_std_low, double log_std_high) {
  CTXRL_CHECK(raw.rank() == 2 && raw.dim(1) == num_gammas * 2 * action_dim)
      << "actor output " << raw.ShapeString() << " for " << num_gammas << " heads of "
      << action_dim << " actions";
  const int64_t r = raw.dim(0);
  // "b (g f) -> b g f", then chunk(2) along f: mean first
  const std::vector<autodiff::BasicVar<T>> parts = autodiff::Split(
      autodiff::Reshape(raw, {r, num_gammas, 2 * action_dim}), 2, {action_dim, action_dim});
  GaussianHeads<T> heads;
  heads.mean = parts[0];
  heads.log_std = SquashLogStd(parts[1], log_std_low, log_std_high);
  return heads;
}

BufferActionTerms MakeBufferActionTerms(const tensor::Tensor& actions) {
  CTXRL_CHECK_EQ(actions.rank(), 2) << "buffer actions " << actions.ShapeString();
  const int64_t r = actions.dim(0), a = actions.dim(1);
  BufferActionTerms terms;
  terms.pre_tanh = tensor::Tensor::Empty({r, 1, a});
  terms.log_jacobian = tensor::Tensor::Empty({r, 1, 1});
  for (int64_t i = 0; i < r; ++i) {
    double log_jacobian = 0.0;
    for (int64_t j = 0; j < a; ++j) {
      const double y = std::clamp(double{actions[i * a + j]}, -0.99, 0.99);
      const double u = std::atanh(y);
      terms.pre_tanh[i * a + j] = static_cast<float>(u);
      // 2 (log 2 - u - softplus(-2u)), softplus evaluated stably
      const double softplus = std::max(-2 * u, 0.0) + std::log1p(std::exp(-std::fabs(2 * u)));
      log_jacobian += 2.0 * (std::log(2.0) - u - softplus);
    }
    terms.log_jacobian[i] = static_cast<float>(log_jacobian);
  }
  return terms;
}

template <typename T>
autodiff::BasicVar<T> TanhGaussianLogProb(const GaussianHeads<T>& heads,
                                          const autodiff::BasicVar<T>& pre_tanh,
                                          const autodiff::BasicVar<T>& log_jacobian) {
  using V = autodiff::BasicVar<T>;
  // log N(u; mean, std) = -((u - mean) / std)^2 / 2 - log std - log(2 pi) / 2
  const V z = (pre_tanh - heads.mean) * autodiff::Exp(autodiff::Neg(heads.log_std));
  const V log_normal = GaussianLogDensity(z, heads.log_std);
  const V log_prob = autodiff::Sum(log_normal, 2, /*keep_dims=*/true) - log_jacobian;
  return autodiff::Clamp(log_prob, -1e3, 1e3);
}

template <typename T>
autodiff::BasicVar<T> SampleTanhGaussian(const GaussianHeads<T>& heads,
                                         const autodiff::BasicVar<T>& noise) {
  const int64_t r = heads.mean.dim(0), g = heads.mean.dim(1), a = heads.mean.dim(2);
  CTXRL_CHECK(noise.rank() == 4 && noise.dim(0) == r && noise.dim(2) == g && noise.dim(3) == a)
      << "action noise " << noise.ShapeString() << " for heads " << heads.mean.ShapeString();
  const int64_t k = noise.dim(1);
  const autodiff::BasicVar<T> mean = autodiff::Reshape(heads.mean, {r, 1, g, a});
  const autodiff::BasicVar<T> std = autodiff::Exp(autodiff::Reshape(heads.log_std, {r, 1, g, a}));
  return autodiff::Reshape(autodiff::Tanh(mean + std * noise), {r, k * g, a});
}

#define CTXRL_INSTANTIATE(T)                                                                   \
  template GaussianHeads<T> SplitGaussianHeads(const autodiff::BasicVar<T>&, int64_t, int64_t, \
                                               double, double);                                \
  template autodiff::BasicVar<T> TanhGaussianLogProb(                                          \
      const GaussianHeads<T>&, const autodiff::BasicVar<T>&, const autodiff::BasicVar<T>&);   \
  template autodiff::BasicVar<T> SampleTanhGaussian(const GaussianHeads<T>&,                   \
                                                    const autodiff::BasicVar<T>&);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

Actor::Actor(const AmagoConfig& config, int64_t state_dim, int64_t action_dim, int num_gammas,
             Rng& rng)
    : num_gammas_(num_gammas),
      action_dim_(action_dim),
      log_std_low_(config.log_std_low()),
      log_std_high_(config.log_std_high()) {
  std::vector<int64_t> sizes = {state_dim};
  for (int64_t width : ActorHiddenSizes(config)) sizes.push_back(width);
  sizes.push_back(num_gammas * 2 * action_dim);
  mlp_ = std::make_unique<nn::Mlp>(sizes, rng, nn::Activation::kLeakyRelu);
}

GaussianHeads<float> Actor::Forward(const autodiff::Var& states) const {
  return SplitGaussianHeads(mlp_->Forward(states), num_gammas_, action_dim_, log_std_low_,
                            log_std_high_);
}

}  // namespace ctxrl::rl::amago
