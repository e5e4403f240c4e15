// File: tensor/gemm.h
//
// Matrix products: Eigen's blocked GEMM kernels fed a per-thread packing arena, with a depth
// blocking fixed independently of the CPU's caches, and Eigen's GEMV / outer product for vector
// shapes; the same product gives the same bits on every x86-64 CPU with AVX-512
// (docs/architecture.md, "Numerics"; docs/benchmarks_log.md has the measurements behind each
// choice).
//
//   Gemm(a, /*transpose_a=*/false, b, /*transpose_b=*/true, 1.0f, 0.0f, out);  // out = a·bᵀ
//   BatchedGemm(w, false, h, false, 1.0f, 0.0f, y);  // y[i] = w[i]·h[i] for every i
#ifndef CTXRL_TENSOR_GEMM_H_
#define CTXRL_TENSOR_GEMM_H_

#include "absl/functional/function_ref.h"
#include "tensor/tensor.h"

namespace ctxrl::tensor {

// out = alpha · op(a) · op(b) + beta · out, with op(x) = x or xᵀ.
// a: [m, k] ([k, m] if transpose_a); b: [k, n] ([n, k] if transpose_b); out: [m, n].
// beta == 0 ignores out's previous values (NaNs included). CHECK-fails on shape mismatch,
// naming all three shapes. REQUIRES: out does not alias a or b.
template <typename T>
void Gemm(const BasicTensor<T>& a, bool transpose_a, const BasicTensor<T>& b, bool transpose_b,
          T alpha, T beta, const BasicTensor<T>& out);

// Batched: out[i] = alpha · op(a[i]) · op(b[i]) + beta · out[i].
// a: [batch, m, k] (or [batch, k, m]); b: [batch, k, n] (or [batch, n, k]); either may
// instead be rank 2, shared by every batch entry; out: [batch, m, n].
template <typename T>
void BatchedGemm(const BasicTensor<T>& a, bool transpose_a, const BasicTensor<T>& b,
                 bool transpose_b, T alpha, T beta, const BasicTensor<T>& out);

// out = x·wᵀ + bias, bias [n] added to every row: x [m, k], w [n, k], out [m, n]. The bias is
// written into out and the product added to it, and a wide out (a hypernetwork's output layer)
// is done in column blocks that stay in cache between the two, which the GEMM threads share;
// the same bits as the fill then Gemm(x, false, w, true, 1, 1, out) at any thread count.
// CHECK-fails on shape mismatch, naming the shapes. REQUIRES: out aliases neither x nor w.
template <typename T>
void Affine(const BasicTensor<T>& x, const BasicTensor<T>& w, const BasicTensor<T>& bias,
            const BasicTensor<T>& out);

// Floating-point operations (2·m·n·k per product) that Gemm and BatchedGemm ran on the
// calling thread since it started; benchmarks use it to report the share of the machine's
// GEMM peak that a whole update reaches.
int64_t GemmFlopsOnThisThread();

// Threads each product may use, process-wide (default 1). With more than one, products of
// at least ~4 MFLOP are split by rows (or columns) of the result across a team of spinning
// helper threads (tensor/spin_team.h). Each part starts where the whole product's register
// tiles do, so results are the same bits at any thread count. A product issued while another
// one holds the team runs on its own thread.
// REQUIRES: threads >= 1. Not to be called while another thread is multiplying.
void SetGemmThreads(int threads);
int GemmThreads();

// Calls task(part, parts) for every part in [0, parts) on the GEMM threads, parts =
// GemmThreads() (task(0, 1) inline with one thread, or while the threads are busy), for work
// that splits into independent pieces each larger than one product: an LSTM's time loop, by
// rows of the batch, or two unequal halves of an update. Products inside a part run on that
// part's thread — but with two parts, once one has ended its thread takes the second half of
// the other's large products — and their FLOPs count on the caller's
// (GemmFlopsOnThisThread). A call inside a part runs task(0, 1) inline.
void ParallelOnGemmThreads(absl::FunctionRef<void(int part, int parts)> task);
// Products (and batches of them) of which an ended part took half, since the process started.
int64_t GemmProductsRelayed();

// Result shapes of the two products; CHECK-fail with both shapes on mismatch.
Shape GemmShape(const Shape& a, bool transpose_a, const Shape& b, bool transpose_b);
Shape BatchedGemmShape(const Shape& a, bool transpose_a, const Shape& b, bool transpose_b);

// Allocating forms.
template <typename T>
BasicTensor<T> MatMul(const BasicTensor<T>& a, const BasicTensor<T>& b, bool transpose_a = false,
                      bool transpose_b = false);
template <typename T>
BasicTensor<T> BatchedMatMul(const BasicTensor<T>& a, const BasicTensor<T>& b,
                             bool transpose_a = false, bool transpose_b = false);

}  // namespace ctxrl::tensor

#endif  // CTXRL_TENSOR_GEMM_H_
