// LSTM context-encoder throughput.
//   BM_LstmEncoderForwardBackward: the shape — batch 240 windows × 25 tokens, 32 wide,
//     LSTM(32, 32), forward to the final h and back (no optimizer). Peer:
//     `bench/run_peer.sh nn/lstm_benchmark_peer.py`.
//   BM_LstmEncoderUpdate: exactly the update of the project's external PyTorch yardstick (not
//     part of the repository): 256 windows × 25 tokens of
//     [s, a, s'] → Linear 32 + ReLU → LSTM(32) → cat(h_T, c_T) → Linear 8 = z → dynamics MLP
//     (s, a, z) → 256 → 256 → obs, MSE on Δs, Adam; args: obs, act. One item = one update:
//       taskset -c 1 bazel-bin/nn/lstm_benchmark --benchmark_min_time=3
//       (the yardstick pinned the same way, one torch thread)
//   _TwoThreads: with two GEMM threads (taskset -c 0,1; the peers with --threads 2).
// Figures: docs/benchmarks_log.md.
#include <vector>

#include "autodiff/ops/ops.h"
#include "base/rng.h"
#include "benchmark/benchmark.h"
#include "nn/adam.h"
#include "nn/linear.h"
#include "nn/lstm.h"
#include "nn/mlp.h"
#include "tensor/gemm.h"
#include "tensor/gemm_counters.h"
#include "tensor/random.h"

namespace ctxrl::nn {
namespace {

using autodiff::Var;
using tensor::Tensor;

void BM_LstmEncoderForwardBackward(benchmark::State& state) {
  const int64_t batch = state.range(0), tokens = state.range(1), width = state.range(2);
  Rng rng(0);
  const Lstm lstm(width, width, 1, rng);
  const Var x = Var::Parameter(tensor::RandomNormal<float>({batch, tokens, width}, rng));
  const int64_t flops_before = tensor::GemmFlopsOnThisThread();
  for (auto _ : state) {
    lstm.parameters().ZeroGrad();
    x.ZeroGrad();
    const Var h = lstm.Forward(x).h[0];
    autodiff::Sum(h).Backward();
    benchmark::DoNotOptimize(x.grad().data());
  }
  state.SetItemsProcessed(state.iterations());
  tensor::SetGemmCounters(state, flops_before);
}
BENCHMARK(BM_LstmEncoderForwardBackward)->Args({240, 25, 32})->Unit(benchmark::kMillisecond);

// The same on two GEMM threads (run with taskset -c 0,1): the time loop runs on half the
// batch per thread, and the large products split.
void BM_LstmEncoderForwardBackward_TwoThreads(benchmark::State& state) {
  tensor::SetGemmThreads(2);
  BM_LstmEncoderForwardBackward(state);
  tensor::SetGemmThreads(1);
}
BENCHMARK(BM_LstmEncoderForwardBackward_TwoThreads)
    ->Args({240, 25, 32})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_LstmEncoderUpdate(benchmark::State& state) {
  const int64_t obs = state.range(0), act = state.range(1);
  const int64_t batch = 256, tokens = 25;
  Rng rng(0);
  const Linear input(2 * obs + act, 32, true, rng);
  const Lstm lstm(32, 32, 1, rng);
  const Linear out(64, 8, true, rng);
  const Mlp dynamics({obs + act + 8, 256, 256, obs}, rng);
  ParameterSet params;
  params.Extend("input", input.parameters());
  params.Extend("lstm", lstm.parameters());
  params.Extend("out", out.parameters());
  params.Extend("dynamics", dynamics.parameters());
  Adam adam(params.vars(), AdamOptions());
  const Var context =
      Var::Constant(tensor::RandomNormal<float>({batch, tokens, 2 * obs + act}, rng));
  const Var s = Var::Constant(tensor::RandomNormal<float>({batch, obs}, rng));
  const Var a = Var::Constant(tensor::RandomUniform<float>({batch, act}, rng, -1, 1));
  const Var ds = Var::Constant(tensor::RandomNormal<float>({batch, obs}, rng, 0, 0.1));
  const int64_t flops_before = tensor::GemmFlopsOnThisThread();
  for (auto _ : state) {
    const LstmOutput<float> enc = lstm.Forward(autodiff::Relu(input.Forward(context)));
    const Var z = out.Forward(autodiff::Concat<float>({enc.h[0], enc.c[0]}, 1));
    const Var loss = autodiff::Mse(dynamics.Forward(autodiff::Concat<float>({s, a, z}, 1)), ds);
    adam.ZeroGrad();
    loss.Backward();
    adam.Step();
    benchmark::DoNotOptimize(loss.value().data());
  }
  state.SetItemsProcessed(state.iterations());
  tensor::SetGemmCounters(state, flops_before);
}
BENCHMARK(BM_LstmEncoderUpdate)->Args({5, 1})->Args({4, 2})->Unit(benchmark::kMillisecond);

// The same with each large product split across two threads (run with taskset -c 0,1).
void BM_LstmEncoderUpdate_TwoThreads(benchmark::State& state) {
  tensor::SetGemmThreads(2);
  BM_LstmEncoderUpdate(state);
  tensor::SetGemmThreads(1);
}
BENCHMARK(BM_LstmEncoderUpdate_TwoThreads)
    ->Args({5, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace ctxrl::nn
