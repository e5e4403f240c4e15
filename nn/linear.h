// File: nn/linear.h
//
// Fully connected layers, as torch.nn.Linear: y = x·Wᵀ + b with W stored [out, in] (PyTorch's
// layout, so weights can be compared and ported one to one) and PyTorch's default
// initialisation U(±1/sqrt(in)) for W and b (nn/init.h).
//
// How layers are written (all of nn/ follows this). The arithmetic of a layer is a free
// function template over the scalar type, `LinearForward<T>`, that takes its weights as
// arguments; the module class (`Linear`) owns float32 parameters in a ParameterSet and calls
// the float instantiation. Tests instantiate the same function in double and check it against
// finite differences (autodiff/gradient_check.h), so the checked code is the code that runs —
// not a double-precision copy of it. Only float and double are instantiated.
//
//   Rng rng(0);
//   Linear layer(/*in=*/17, /*out=*/256, /*bias=*/true, rng);
//   Var y = layer.Forward(x);            // x [batch, 17] -> y [batch, 256]
#ifndef CTXRL_NN_LINEAR_H_
#define CTXRL_NN_LINEAR_H_

#include <cstdint>

#include "autodiff/var.h"
#include "base/rng.h"
#include "nn/parameter_set.h"

namespace ctxrl::nn {

// y = x·weightᵀ + bias: one GEMM (weight transposed in place) and one broadcast add.
// x: [..., in] (rank >= 1; leading axes are flattened for the product and restored);
// weight: [out, in]; bias: [out], or undefined for no bias. Returns [..., out].
// CHECK-fails naming the shapes if x's last axis is not `in`.
template <typename T>
autodiff::BasicVar<T> LinearForward(const autodiff::BasicVar<T>& x,
                                    const autodiff::BasicVar<T>& weight,
                                    const autodiff::BasicVar<T>& bias);

class Linear {
 public:
  // A layer from `in` to `out` features, parameters "weight" [out, in] and, if `bias`,
  // "bias" [out], drawn from `rng` in that order. REQUIRES: in > 0, out > 0.
  Linear(int64_t in, int64_t out, bool bias, Rng& rng);

  // x: [..., in] -> [..., out] (typically [batch, in] -> [batch, out]).
  autodiff::Var Forward(const autodiff::Var& x) const;

  int64_t in_features() const { return in_; }
  int64_t out_features() const { return out_; }
  const autodiff::Var& weight() const { return weight_; }  // [out, in]
  const autodiff::Var& bias() const { return bias_; }      // [out]; undefined without bias
  const ParameterSet& parameters() const { return parameters_; }

 private:
  int64_t in_;
  int64_t out_;
  ParameterSet parameters_;
  autodiff::Var weight_;
  autodiff::Var bias_;
};

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_LINEAR_H_
