// File: autodiff/ops/matmul.h
//
// Matrix products (Eigen GEMM underneath; see tensor/gemm.h).
#ifndef CTXRL_AUTODIFF_OPS_MATMUL_H_
#define CTXRL_AUTODIFF_OPS_MATMUL_H_

#include "autodiff/var.h"

namespace ctxrl::autodiff {

// op(a) · op(b): a [m, k] (or [k, m] transposed), b [k, n] (or [n, k]) -> [m, n].
// Mismatched inner dimensions CHECK-fail naming both shapes.
template <typename T>
BasicVar<T> MatMul(const BasicVar<T>& a, const BasicVar<T>& b, bool transpose_a = false,
                   bool transpose_b = false);

// Per-entry products: a [batch, m, k], b [batch, k, n] -> [batch, m, n]; either operand may
// be rank 2 and shared by the whole batch (its gradient then sums over the batch). This is
// how per-sample hypernetwork weights are applied: one batched product, no per-sample loop.
template <typename T>
BasicVar<T> BatchedMatMul(const BasicVar<T>& a, const BasicVar<T>& b, bool transpose_a = false,
                          bool transpose_b = false);

// x·weightᵀ + bias, a Linear layer in one op: the product accumulates onto the broadcast bias
// (no zero fill, no separate add pass, and no copy of the output gradient in backward).
// x [n, in]; weight [out, in]; bias [out] -> [n, out]. Equal to MatMul(x, weight, false, true)
// + bias, bit for bit when in fits one GEMM depth block. CHECK-fails naming the shapes.
template <typename T>
BasicVar<T> Affine(const BasicVar<T>& x, const BasicVar<T>& weight, const BasicVar<T>& bias);

}  // namespace ctxrl::autodiff

#endif  // CTXRL_AUTODIFF_OPS_MATMUL_H_
