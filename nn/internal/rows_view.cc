#include "nn/internal/rows_view.h"

#include "autodiff/op.h"
#include "base/check.h"

namespace ctxrl::nn::internal {
namespace {

CTXRL_AUTODIFF_OP(kRowsView, "nn_rows_view");

}  // namespace

template <typename T>
autodiff::BasicVar<T> RowsView(const autodiff::BasicVar<T>& x, int64_t start, int64_t count) {
  CTXRL_CHECK(x.rank() >= 1 && start >= 0 && count >= 0 && start + count <= x.dim(0))
      << "RowsView(" << start << ", " << count << ") of " << x.ShapeString();
  return autodiff::MakeViewOp<T>(
      kRowsView, x.value().Rows(start, count), x,
      [start, count](const autodiff::OpInputs<T>&, const tensor::BasicTensor<T>&,
                     const tensor::BasicTensor<T>& gy, autodiff::GradSink<T>& sink) {
        if (sink.needs(0)) sink.grad(0).Rows(start, count).array() += gy.array();
      });
}

template autodiff::BasicVar<float> RowsView(const autodiff::BasicVar<float>&, int64_t, int64_t);
template autodiff::BasicVar<double> RowsView(const autodiff::BasicVar<double>&, int64_t, int64_t);

}  // namespace ctxrl::nn::internal
