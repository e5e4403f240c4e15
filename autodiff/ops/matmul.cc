#include "autodiff/ops/matmul.h"


#include "autodiff/op.h"
#include "base/check.h"
#include "tensor/gemm.h"

namespace ctxrl::autodiff {
namespace {

using tensor::BasicTensor;

CTXRL_AUTODIFF_OP(kMatMul, "matmul");
CTXRL_AUTODIFF_OP(kBatchedMatMul, "batched_matmul");
CTXRL_AUTODIFF_OP(kAffine, "affine");

// the gradients of y = op(a)·op(b) for one pair of matrices, through `gemm` (which applies
// the caller's beta):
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
        // each gradient is one whole product: stored (beta 0) when it is the first writer
        for (int i = 0; i < 2; ++i) {
          if (!sink.needs(i)) continue;
          const typename GradSink<T>::Target target = sink.full_write(i);
          ProductGradients<T>(in.value(0), transpose_a, in.value(1), transpose_b, gy,
                              i == 0 ? &target.grad : nullptr, i == 1 ? &target.grad : nullptr,
                              [&target](const BasicTensor<T>& x, bool tx, const BasicTensor<T>& z,
                                        bool tz, const BasicTensor<T>& out) {
                                tensor::Gemm(x, tx, z, tz, T(1), target.beta, out);
                              });
        }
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
        // each per-entry gradient is one whole product (stored when its buffer is fresh); a
        // shared rank-2 operand's gradient sums the products of every entry
        for (int g = 0; g < 2; ++g) {
          if (!sink.needs(g)) continue;
          const typename GradSink<T>::Target target = sink.full_write(g);
          const bool shared = in.value(g).rank() == 2;
          for (int64_t i = 0; i < batch; ++i) {
            const BasicTensor<T> out = entry(target.grad, i);
            const T beta = shared && i > 0 ? T(1) : target.beta;
            ProductGradients<T>(entry(a_value, i), transpose_a, entry(b_value, i), transpose_b,
                                entry(gy, i), g == 0 ? &out : nullptr, g == 1 ? &out : nullptr,
                                [beta](const BasicTensor<T>& x, bool tx, const BasicTensor<T>& z,
                                       bool tz, const BasicTensor<T>& o) {
                                  tensor::Gemm(x, tx, z, tz, T(1), beta, o);
                                });
          }
        }
      });
}

template <typename T>
BasicVar<T> Affine(const BasicVar<T>& x, const BasicVar<T>& weight, const BasicVar<T>& bias) {
  const tensor::Shape shape = tensor::GemmShape(x.shape(), false, weight.shape(), true);
  CTXRL_CHECK(bias.rank() == 1 && bias.dim(0) == shape.dim(1))
      << "Affine bias " << bias.ShapeString() << " for x " << x.ShapeString() << " weight "
      << weight.ShapeString();
  return MakeOp<T>(
      kAffine, shape, {x, weight, bias},
      [](const OpInputs<T>& in, const BasicTensor<T>& y) {
        tensor::Affine(in.value(0), in.value(1), in.value(2), y);
      },
      [](const OpInputs<T>& in, const BasicTensor<T>&, const BasicTensor<T>& gy,
         GradSink<T>& sink) {
        if (sink.needs(0)) {
          const typename GradSink<T>::Target target = sink.full_write(0);
          tensor::Gemm(gy, false, in.value(1), false, T(1), target.beta, target.grad);
        }
        if (sink.needs(1)) {
          const typename GradSink<T>::Target target = sink.full_write(1);
          tensor::Gemm(gy, true, in.value(0), false, T(1), target.beta, target.grad);
        }
        if (sink.needs(2)) AccumulateSum(sink, 2, gy, T(1));
      });
}

#define CTXRL_INSTANTIATE(T)                                                              \
  template BasicVar<T> MatMul<T>(const BasicVar<T>&, const BasicVar<T>&, bool, bool);     \
  template BasicVar<T> BatchedMatMul<T>(const BasicVar<T>&, const BasicVar<T>&, bool, bool); \
  template BasicVar<T> Affine<T>(const BasicVar<T>&, const BasicVar<T>&, const BasicVar<T>&);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::autodiff
