#include "nn/linear.h"

#include "autodiff/ops/arithmetic.h"
#include "autodiff/ops/matmul.h"
#include "autodiff/ops/shape.h"
#include "base/check.h"
#include "nn/init.h"

namespace ctxrl::nn {

template <typename T>
autodiff::BasicVar<T> LinearForward(const autodiff::BasicVar<T>& x,
                                    const autodiff::BasicVar<T>& weight,
                                    const autodiff::BasicVar<T>& bias) {
  CTXRL_CHECK_EQ(weight.rank(), 2) << "Linear weight " << weight.ShapeString();
  CTXRL_CHECK_GE(x.rank(), 1) << "Linear input " << x.ShapeString();
  CTXRL_CHECK_EQ(x.dim(-1), weight.dim(1))
      << "Linear input " << x.ShapeString() << " weight " << weight.ShapeString();
  const int64_t in = weight.dim(1), out = weight.dim(0);
  // flatten leading axes so that the product is a single GEMM
  const bool flat = x.rank() == 2;
  const autodiff::BasicVar<T> x2 = flat ? x : autodiff::Reshape(x, {x.value().size() / in, in});
  // Affine checks the bias against the weight, naming both
  const autodiff::BasicVar<T> y =
      bias.defined() ? autodiff::Affine(x2, weight, bias)
                     : autodiff::MatMul(x2, weight, /*transpose_a=*/false, /*transpose_b=*/true);
  if (flat) return y;
  std::vector<int64_t> dims(x.shape().dims().begin(), x.shape().dims().end());
  dims.back() = out;
  return autodiff::Reshape(y, tensor::Shape(dims));
}

template autodiff::BasicVar<float> LinearForward(const autodiff::BasicVar<float>&,
                                                 const autodiff::BasicVar<float>&,
                                                 const autodiff::BasicVar<float>&);
template autodiff::BasicVar<double> LinearForward(const autodiff::BasicVar<double>&,
                                                  const autodiff::BasicVar<double>&,
                                                  const autodiff::BasicVar<double>&);

Linear::Linear(int64_t in, int64_t out, bool bias, Rng& rng) : in_(in), out_(out) {
  CTXRL_CHECK(in > 0 && out > 0) << "Linear(" << in << ", " << out << ")";
  weight_ = parameters_.Add("weight", UniformFanIn({out, in}, in, rng));
  if (bias) bias_ = parameters_.Add("bias", UniformFanIn({out}, in, rng));
}

autodiff::Var Linear::Forward(const autodiff::Var& x) const {
  return LinearForward(x, weight_, bias_);
}

}  // namespace ctxrl::nn
