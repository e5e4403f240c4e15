// GEMM throughput at the shapes that dominate an update, one thread each, in the same run:
// ctxrl's Gemm (Eigen kernels with a persistent packing arena), Eigen's own `c = a * b` (which
// allocates its packing blocks per call), and OpenBLAS's sgemm with this machine's
// OPENBLAS_CORETYPE, as tests and CI run it.
#include <openblas-pthread/cblas.h>

#include "Eigen/Core"
#include "base/rng.h"
#include "benchmark/benchmark.h"
#include "tensor/gemm.h"
#include "tensor/random.h"

namespace ctxrl::tensor {
namespace {

void SetFlops(benchmark::State& state, int64_t m, int64_t k, int64_t n) {
  state.counters["GFLOP/s"] = benchmark::Counter(
      static_cast<double>(2 * m * k * n) * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

// args: m, k, n, transpose_b
void BM_GemmCtxrl(benchmark::State& state) {
  const int64_t m = state.range(0), k = state.range(1), n = state.range(2);
  const bool tb = state.range(3) != 0;
  Rng rng(0);
  Tensor a = RandomNormal<float>({m, k}, rng);
  Tensor b = RandomNormal<float>(tb ? Shape({n, k}) : Shape({k, n}), rng);
  Tensor c = Tensor::Empty({m, n});
  for (auto _ : state) {
    Gemm(a, false, b, tb, 1.0f, 0.0f, c);
    benchmark::DoNotOptimize(c.data());
    benchmark::ClobberMemory();
  }
  SetFlops(state, m, k, n);
}

// ctxrl's Gemm split across two threads (run with both cores: taskset -c 0,1)
void BM_GemmCtxrlTwoThreads(benchmark::State& state) {
  SetGemmThreads(2);
  BM_GemmCtxrl(state);
  SetGemmThreads(1);
}

void BM_GemmEigenPlain(benchmark::State& state) {
  using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int64_t m = state.range(0), k = state.range(1), n = state.range(2);
  const bool tb = state.range(3) != 0;
  const Matrix a = Matrix::Random(m, k), b = Matrix::Random(tb ? n : k, tb ? k : n);
  Matrix c(m, n);
  for (auto _ : state) {
    if (tb) {
      c.noalias() = a * b.transpose();
    } else {
      c.noalias() = a * b;
    }
    benchmark::DoNotOptimize(c.data());
    benchmark::ClobberMemory();
  }
  SetFlops(state, m, k, n);
}

void BM_GemmOpenBlas(benchmark::State& state) {
  const int64_t m = state.range(0), k = state.range(1), n = state.range(2);
  const bool tb = state.range(3) != 0;
  openblas_set_num_threads(1);
  state.SetLabel(openblas_get_corename());
  Rng rng(0);
  Tensor a = RandomNormal<float>({m, k}, rng);
  Tensor b = RandomNormal<float>(tb ? Shape({n, k}) : Shape({k, n}), rng);
  Tensor c = Tensor::Empty({m, n});
  for (auto _ : state) {
    cblas_sgemm(CblasRowMajor, CblasNoTrans, tb ? CblasTrans : CblasNoTrans, static_cast<int>(m),
                static_cast<int>(n), static_cast<int>(k), 1.0f, a.data(), static_cast<int>(k),
                b.data(), static_cast<int>(tb ? k : n), 0.0f, c.data(), static_cast<int>(n));
    benchmark::DoNotOptimize(c.data());
    benchmark::ClobberMemory();
  }
  SetFlops(state, m, k, n);
}

// batch of per-sample adapter products: [240, 32, 256] x [240, 256, 1]
void BM_BatchedGemmAdapter(benchmark::State& state) {
  const int64_t batch = state.range(0), m = state.range(1), k = state.range(2);
  Rng rng(0);
  Tensor w = RandomNormal<float>({batch, m, k}, rng);
  Tensor h = RandomNormal<float>({batch, k, 1}, rng);
  Tensor out = Tensor::Empty({batch, m, 1});
  for (auto _ : state) {
    BatchedGemm(w, false, h, false, 1.0f, 0.0f, out);
    benchmark::DoNotOptimize(out.data());
  }
  SetFlops(state, batch * m, k, 1);
  state.SetBytesProcessed(state.iterations() * batch * m * k * 4);
}

// the rows of the networks that share one sample's adapter weights, against those weights, as
// AdaptedMlp::ForwardSharingAdapter runs them. args: batch, rows, in, out, transpose_b.
// transpose_b = 1: the forward products [batch, rows, in] x [batch, out, in]ᵀ (in, out = 256, 32:
// the adapter's first; 32, 256: its second); 0: their input gradients [batch, rows, in] x
// [batch, in, out] (in, out = 32, 256: the first's; 256, 32: the second's)
void BM_BatchedGemmSharedRows(benchmark::State& state) {
  const int64_t batch = state.range(0), rows = state.range(1), in = state.range(2),
                out_features = state.range(3);
  const bool tb = state.range(4) != 0;
  Rng rng(0);
  Tensor h = RandomNormal<float>({batch, rows, in}, rng);
  Tensor w = RandomNormal<float>(
      tb ? Shape({batch, out_features, in}) : Shape({batch, in, out_features}), rng);
  Tensor out = Tensor::Empty({batch, rows, out_features});
  for (auto _ : state) {
    BatchedGemm(h, false, w, tb, 1.0f, 0.0f, out);
    benchmark::DoNotOptimize(out.data());
  }
  SetFlops(state, batch * rows, in, out_features);
  state.SetBytesProcessed(state.iterations() * batch * out_features * in * 4);
}

#define CTXRL_GEMM_SHAPES                                              \
  ->Args({240, 256, 256, 0})   /* hidden layer, forward */            \
      ->Args({240, 256, 256, 1}) /* same, weight transposed */         \
      ->Args({240, 64, 16672, 0}) /* hypernetwork output layer */      \
      ->Args({20, 64, 16672, 1}) /* DA: 20 contexts, output layer */  \
      ->Args({20, 16672, 64, 0}) /* DA: its input gradient */           \
      ->Args({240, 256, 12, 0}) /* narrow output layer (OpenBLAS) */   \
      ->Args({240, 32, 128, 1}) /* LSTM step h·W_hhᵀ, batch-major */   \
      ->Args({128, 32, 240, 0}) /* the same feature-major: W_hh·hᵀ */  \
      ->Args({240, 128, 32, 0}) /* LSTM step back, da·W_hh */          \
      ->Args({32, 128, 240, 0}) /* the same feature-major */           \
      ->Args({128, 6000, 32, 0}) /* LSTM dW_ih-like: narrow n, deep k */ \
      ->Args({1024, 1024, 1024, 0}) /* large square: the machine's peak */

BENCHMARK(BM_GemmCtxrl) CTXRL_GEMM_SHAPES;
BENCHMARK(BM_GemmCtxrlTwoThreads) CTXRL_GEMM_SHAPES->UseRealTime();
BENCHMARK(BM_GemmEigenPlain) CTXRL_GEMM_SHAPES;
BENCHMARK(BM_GemmOpenBlas) CTXRL_GEMM_SHAPES;
BENCHMARK(BM_BatchedGemmAdapter)->Args({240, 32, 256})->Args({240, 256, 32});
BENCHMARK(BM_BatchedGemmSharedRows)
    ->ArgsProduct({{240}, {2, 3, 5, 8}, {256}, {32}, {1}})
    ->ArgsProduct({{240}, {2, 3, 5, 8}, {32}, {256}, {1}})
    ->ArgsProduct({{240}, {2, 3, 5, 8}, {32}, {256}, {0}})
    ->ArgsProduct({{240}, {2, 3, 5, 8}, {256}, {32}, {0}});

}  // namespace
}  // namespace ctxrl::tensor
