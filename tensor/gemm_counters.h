// File: tensor/gemm_counters.h
//
// Benchmark counters for the GEMM work of a whole step (an update, a forward+backward pass):
// GEMM GFLOP per iteration and the GEMM GFLOP/s reached, to set against the machine's single-
// product peak from //tensor:gemm_benchmark (1024³, one core).
//
//   const int64_t flops_before = tensor::GemmFlopsOnThisThread();
//   for (auto _ : state) Update();
//   tensor::SetGemmCounters(state, flops_before);
#ifndef CTXRL_TENSOR_GEMM_COUNTERS_H_
#define CTXRL_TENSOR_GEMM_COUNTERS_H_

#include <cstdint>

#include "benchmark/benchmark.h"
#include "tensor/gemm.h"

namespace ctxrl::tensor {

inline void SetGemmCounters(benchmark::State& state, int64_t flops_before) {
  const double gflop = static_cast<double>(GemmFlopsOnThisThread() - flops_before) * 1e-9;
  state.counters["GEMM_GFLOP/iter"] = gflop / static_cast<double>(state.iterations());
  // a rate over the benchmark's own clock (real time under UseRealTime, else CPU time)
  state.counters["GEMM_GFLOP/s"] = benchmark::Counter(gflop, benchmark::Counter::kIsRate);
}

}  // namespace ctxrl::tensor

#endif  // CTXRL_TENSOR_GEMM_COUNTERS_H_
