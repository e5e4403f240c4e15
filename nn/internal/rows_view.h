// File: nn/internal/rows_view.h
//
// A zero-copy view of consecutive rows of a Var, for nn/hypernetwork.cc: the hypernetwork's
// output layer is applied block by block (one GEMM per generated tensor, on a view of the
// weight's rows), so that its 16 672-wide output is never materialised and then sliced.
#ifndef CTXRL_NN_INTERNAL_ROWS_VIEW_H_
#define CTXRL_NN_INTERNAL_ROWS_VIEW_H_

#include <cstdint>

#include "autodiff/var.h"

namespace ctxrl::nn::internal {

// x[start : start + count] along axis 0, sharing x's buffer; the gradient is added into the
// same rows of x's gradient. REQUIRES: rank >= 1, the rows in range (CHECK names the shape).
template <typename T>
autodiff::BasicVar<T> RowsView(const autodiff::BasicVar<T>& x, int64_t start, int64_t count);

}  // namespace ctxrl::nn::internal

#endif  // CTXRL_NN_INTERNAL_ROWS_VIEW_H_
