#include "nn/normalization.h"

#include <limits>
#include <vector>

#include "autodiff/ops/arithmetic.h"
#include "autodiff/ops/math.h"
#include "autodiff/ops/reduce.h"
#include "autodiff/ops/shape.h"
#include "autodiff/ops/softmax.h"
#include "base/check.h"

namespace ctxrl::nn {
namespace {

// (x − mean) / sqrt(var + ε) along `axis`, then the optional affine part over the last axis
template <typename T>
autodiff::BasicVar<T> Standardize(const autodiff::BasicVar<T>& x, int axis,
                                  const autodiff::BasicVar<T>& gain,
                                  const autodiff::BasicVar<T>& bias, double epsilon) {
  const autodiff::BasicVar<T> centered = x - autodiff::Mean(x, axis, /*keep_dims=*/true);
  const autodiff::BasicVar<T> variance =
      autodiff::Mean(autodiff::Square(centered), axis, /*keep_dims=*/true);
  autodiff::BasicVar<T> y = centered / autodiff::Sqrt(variance + epsilon);
  if (gain.defined()) {
    CTXRL_CHECK(gain.rank() == 1 && gain.dim(0) == x.dim(-1))
        << "normalisation gain " << gain.ShapeString() << " for input " << x.ShapeString();
    y = y * gain;
  }
  if (bias.defined()) {
    CTXRL_CHECK(bias.rank() == 1 && bias.dim(0) == x.dim(-1))
        << "normalisation bias " << bias.ShapeString() << " for input " << x.ShapeString();
    y = y + bias;
  }
  return y;
}

}  // namespace

template <typename T>
autodiff::BasicVar<T> LayerNormForward(const autodiff::BasicVar<T>& x,
                                       const autodiff::BasicVar<T>& gain,
                                       const autodiff::BasicVar<T>& bias, double epsilon) {
  CTXRL_CHECK_GE(x.rank(), 1) << "LayerNorm input " << x.ShapeString();
  return Standardize(x, -1, gain, bias, epsilon);
}

template <typename T>
autodiff::BasicVar<T> AvgL1Norm(const autodiff::BasicVar<T>& x, double epsilon) {
  CTXRL_CHECK_GE(x.rank(), 1) << "AvgL1Norm input " << x.ShapeString();
  const autodiff::BasicVar<T> scale =
      autodiff::Clamp(autodiff::Mean(autodiff::Abs(x), -1, /*keep_dims=*/true), epsilon,
                      std::numeric_limits<double>::infinity());
  return x / scale;
}

template <typename T>
autodiff::BasicVar<T> SimNorm(const autodiff::BasicVar<T>& x, int64_t group) {
  CTXRL_CHECK(x.rank() >= 1 && group > 0 && x.dim(-1) % group == 0)
      << "SimNorm group " << group << " for input " << x.ShapeString();
  std::vector<int64_t> grouped(x.shape().dims().begin(), x.shape().dims().end());
  grouped.back() /= group;
  grouped.push_back(group);
  const autodiff::BasicVar<T> y =
      autodiff::Softmax(autodiff::Reshape(x, tensor::Shape(grouped)), -1);
  return autodiff::Reshape(y, x.shape());
}

template <typename T>
autodiff::BasicVar<T> WindowNormForward(const autodiff::BasicVar<T>& x,
                                        const autodiff::BasicVar<T>& gain,
                                        const autodiff::BasicVar<T>& bias, double epsilon) {
  CTXRL_CHECK_EQ(x.rank(), 3) << "WindowNorm wants [batch, tokens, features], got "
                              << x.ShapeString();
  return Standardize(x, 1, gain, bias, epsilon);
}

#define CTXRL_NN_INSTANTIATE_NORMS(T)                                                    \
  template autodiff::BasicVar<T> LayerNormForward(const autodiff::BasicVar<T>&,          \
                                                  const autodiff::BasicVar<T>&,          \
                                                  const autodiff::BasicVar<T>&, double); \
  template autodiff::BasicVar<T> AvgL1Norm(const autodiff::BasicVar<T>&, double);        \
  template autodiff::BasicVar<T> SimNorm(const autodiff::BasicVar<T>&, int64_t);         \
  template autodiff::BasicVar<T> WindowNormForward(const autodiff::BasicVar<T>&,         \
                                                   const autodiff::BasicVar<T>&,         \
                                                   const autodiff::BasicVar<T>&, double);
CTXRL_NN_INSTANTIATE_NORMS(float)
CTXRL_NN_INSTANTIATE_NORMS(double)
#undef CTXRL_NN_INSTANTIATE_NORMS

LayerNorm::LayerNorm(int64_t features, double epsilon) : epsilon_(epsilon) {
  CTXRL_CHECK_GT(features, 0) << "LayerNorm features";
  gain_ = parameters_.Add("weight", tensor::Tensor::Full({features}, 1.0f));
  bias_ = parameters_.Add("bias", tensor::Tensor::Zeros({features}));
}

autodiff::Var LayerNorm::Forward(const autodiff::Var& x) const {
  return LayerNormForward(x, gain_, bias_, epsilon_);
}

WindowNorm::WindowNorm(int64_t features, double epsilon) : epsilon_(epsilon) {
  CTXRL_CHECK_GT(features, 0) << "WindowNorm features";
  gain_ = parameters_.Add("weight", tensor::Tensor::Full({features}, 1.0f));
  bias_ = parameters_.Add("bias", tensor::Tensor::Zeros({features}));
}

autodiff::Var WindowNorm::Forward(const autodiff::Var& x) const {
  return WindowNormForward(x, gain_, bias_, epsilon_);
}

}  // namespace ctxrl::nn
