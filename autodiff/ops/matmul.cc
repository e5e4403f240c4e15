#include "autodiff/ops/matmul.h"

#include "autodiff/op.h"
#include "tensor/gemm.h"

namespace ctxrl::autodiff {
namespace {

using tensor::BasicTensor;

CTXRL_AUTODIFF_OP(kMatMul, "matmul");
CTXRL_AUTODIFF_OP(kBatchedMatMul, "batched_matmul");

// the gradients of y = op(a)·op(b) for one pair of matrices, accumulated (beta = 1):
// da = dy·op(b)ᵀ (transposed back if a was), db = op(a)ᵀ·dy (likewise)
template <typename T, typename GemmFn>
void ProductGradients(const BasicTensor<T>& a, bool ta, const BasicTensor<T>& b, bool tb,
                      const BasicTensor<T>& gy, const BasicTensor<T>* ga,
                      const BasicTensor<T>* gb, GemmFn gemm) {
  if (ga != nullptr) {
    if (!ta) {
      gemm(gy, false, b, !tb, *ga);
    } else {
      gemm(b, tb, gy, true, *ga);
    }
  }
  if (gb != nullptr) {
    if (!tb) {
      gemm(a, !ta, gy, false, *gb);
    } else {
      gemm(gy, true, a, ta, *gb);
    }
  }
}

}  // namespace

template <typename T>
BasicVar<T> MatMul(const BasicVar<T>& a, const BasicVar<T>& b, bool transpose_a,
                   bool transpose_b) {
  const tensor::Shape shape = tensor::GemmShape(a.shape(), transpose_a, b.shape(), transpose_b);
  return MakeOp<T>(
      kMatMul, shape, {a, b},
      [transpose_a, transpose_b](const OpInputs<T>& in, const BasicTensor<T>& y) {
        tensor::Gemm(in.value(0), transpose_a, in.value(1), transpose_b, T(1), T(0), y);
      },
      [transpose_a, transpose_b](const OpInputs<T>& in, const BasicTensor<T>&,
                                 const BasicTensor<T>& gy, GradSink<T>& sink) {
        ProductGradients<T>(in.value(0), transpose_a, in.value(1), transpose_b, gy,
                            sink.needs(0) ? &sink.grad(0) : nullptr,
                            sink.needs(1) ? &sink.grad(1) : nullptr,
                            [](const BasicTensor<T>& x, bool tx, const BasicTensor<T>& z, bool tz,
                               const BasicTensor<T>& out) {
                              tensor::Gemm(x, tx, z, tz, T(1), T(1), out);
                            });
      });
}

template <typename T>
BasicVar<T> BatchedMatMul(const BasicVar<T>& a, const BasicVar<T>& b, bool transpose_a,
                          bool transpose_b) {
  const tensor::Shape shape =
      tensor::BatchedGemmShape(a.shape(), transpose_a, b.shape(), transpose_b);
  return MakeOp<T>(
      kBatchedMatMul, shape, {a, b},
      [transpose_a, transpose_b](const OpInputs<T>& in, const BasicTensor<T>& y) {
        tensor::BatchedGemm(in.value(0), transpose_a, in.value(1), transpose_b, T(1), T(0), y);
      },
      [transpose_a, transpose_b](const OpInputs<T>& in, const BasicTensor<T>&,
                                 const BasicTensor<T>& gy, GradSink<T>& sink) {
        const BasicTensor<T>& a_value = in.value(0);
        const BasicTensor<T>& b_value = in.value(1);
        const int64_t batch = gy.dim(0);
        // batch entry i of a rank-3 tensor, or the shared rank-2 operand itself
        auto entry = [](const BasicTensor<T>& x, int64_t i) {
          return x.rank() == 2 ? x : x.Rows(i, 1).Reshape({x.dim(1), x.dim(2)});
        };
        const BasicTensor<T>* ga = sink.needs(0) ? &sink.grad(0) : nullptr;
        const BasicTensor<T>* gb = sink.needs(1) ? &sink.grad(1) : nullptr;
        for (int64_t i = 0; i < batch; ++i) {
          const BasicTensor<T> gai = ga ? entry(*ga, i) : BasicTensor<T>();
          const BasicTensor<T> gbi = gb ? entry(*gb, i) : BasicTensor<T>();
          ProductGradients<T>(entry(a_value, i), transpose_a, entry(b_value, i), transpose_b, entry(gy, i),
                              ga ? &gai : nullptr, gb ? &gbi : nullptr,
                              [](const BasicTensor<T>& x, bool tx, const BasicTensor<T>& z,
                                 bool tz, const BasicTensor<T>& out) {
                                tensor::Gemm(x, tx, z, tz, T(1), T(1), out);
                              });
        }
      });
}

#define CTXRL_INSTANTIATE(T)                                                              \
  template BasicVar<T> MatMul<T>(const BasicVar<T>&, const BasicVar<T>&, bool, bool);     \
  template BasicVar<T> BatchedMatMul<T>(const BasicVar<T>&, const BasicVar<T>&, bool, bool);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::autodiff
