// File: nn/normalization.h
//
// The four normalisations the paper ablates (§4.1, Appendix A) for the context encoder's
// input embedding and its output z:
//   LayerNorm   (x − mean) / sqrt(var + ε) · gain + bias over the last axis (Ba et al. 2016);
//   AvgL1Norm   x / max(mean|x|, 1e-8) over the last axis (TD7; the paper's Eq. 2);
//   SimNorm     softmax within consecutive groups of V features (TD-MPC2; DMA* uses V = 4 on
//               z ∈ R⁸, two simplices, no temperature);
//   WindowNorm  like LayerNorm, but the statistics run over the tokens (transitions) of the
//               window, per feature: x [batch, tokens, features].
// Each is a function template over the scalar (see nn/linear.h for why), composed from
// autodiff primitives; LayerNorm and WindowNorm also come as modules owning their gain and
// bias. Variances are biased (divide by n), as in torch.nn.LayerNorm.
#ifndef CTXRL_NN_NORMALIZATION_H_
#define CTXRL_NN_NORMALIZATION_H_

#include <cstdint>

#include "autodiff/var.h"
#include "nn/parameter_set.h"

namespace ctxrl::nn {

// x: [..., features]; gain, bias: [features] or undefined (no affine part). Returns x's shape.
template <typename T>
autodiff::BasicVar<T> LayerNormForward(const autodiff::BasicVar<T>& x,
                                       const autodiff::BasicVar<T>& gain,
                                       const autodiff::BasicVar<T>& bias, double epsilon = 1e-5);

// x / max(mean(|x|, last axis), epsilon). x: [..., features]; returns x's shape. The gradient
// does not flow through the max when the floor is active (as torch's clamp).
template <typename T>
autodiff::BasicVar<T> AvgL1Norm(const autodiff::BasicVar<T>& x, double epsilon = 1e-8);

// Softmax within each consecutive group of `group` features of the last axis.
// x: [..., features]; returns x's shape. REQUIRES: features % group == 0 (CHECK names both).
template <typename T>
autodiff::BasicVar<T> SimNorm(const autodiff::BasicVar<T>& x, int64_t group);

// Normalises each (sample, feature) over the token axis: x [batch, tokens, features];
// gain, bias [features] or undefined. Returns [batch, tokens, features].
// REQUIRES: rank 3 (CHECK names the shape).
template <typename T>
autodiff::BasicVar<T> WindowNormForward(const autodiff::BasicVar<T>& x,
                                        const autodiff::BasicVar<T>& gain,
                                        const autodiff::BasicVar<T>& bias, double epsilon = 1e-5);

// torch.nn.LayerNorm(features) with elementwise affine: "weight" (ones) and "bias" (zeros).
class LayerNorm {
 public:
  explicit LayerNorm(int64_t features, double epsilon = 1e-5);
  // x: [..., features] -> same shape.
  autodiff::Var Forward(const autodiff::Var& x) const;
  const ParameterSet& parameters() const { return parameters_; }

 private:
  double epsilon_;
  ParameterSet parameters_;
  autodiff::Var gain_;
  autodiff::Var bias_;
};

// WindowNorm with a learned per-feature "weight" (ones) and "bias" (zeros).
class WindowNorm {
 public:
  explicit WindowNorm(int64_t features, double epsilon = 1e-5);
  // x: [batch, tokens, features] -> same shape.
  autodiff::Var Forward(const autodiff::Var& x) const;
  const ParameterSet& parameters() const { return parameters_; }

 private:
  double epsilon_;
  ParameterSet parameters_;
  autodiff::Var gain_;
  autodiff::Var bias_;
};

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_NORMALIZATION_H_
