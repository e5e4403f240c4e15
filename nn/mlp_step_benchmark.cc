// One eager training step of a critic-sized MLP (30 → 256 → 256 → 1, batch 240): forward,
// MSE, backward, Adam. Compare with `bench/run_peer.sh nn/mlp_step_peer.py` (PyTorch, same shapes)
// in the same run: see docs/benchmarks_log.md.
#include <cstdint>

#include "autodiff/compiled_graph.h"
#include "autodiff/ops/ops.h"
#include "base/heap_counter.h"
#include "base/rng.h"
#include "benchmark/benchmark.h"
#include "nn/adam.h"
#include "nn/init.h"
#include "tensor/allocator.h"
#include "tensor/random.h"

namespace ctxrl::nn {
namespace {

using autodiff::Var;
using tensor::Tensor;

void BM_MlpTrainStep(benchmark::State& state) {
  const int64_t batch = state.range(0), in = state.range(1), hidden = state.range(2);
  Rng rng(0);
  Var w1 = Var::Parameter(UniformFanIn({in, hidden}, in, rng));
  Var b1 = Var::Parameter(UniformFanIn({hidden}, in, rng));
  Var w2 = Var::Parameter(UniformFanIn({hidden, hidden}, hidden, rng));
  Var b2 = Var::Parameter(UniformFanIn({hidden}, hidden, rng));
  Var w3 = Var::Parameter(UniformFanIn({hidden, 1}, hidden, rng));
  Var b3 = Var::Parameter(UniformFanIn({1}, hidden, rng));
  Adam adam({w1, b1, w2, b2, w3, b3}, AdamOptions());
  const Var x = Var::Constant(tensor::RandomNormal<float>({batch, in}, rng));
  const Var y = Var::Constant(tensor::RandomNormal<float>({batch, 1}, rng));
  auto loss_of = [&](const Var& inputs, const Var& targets) {
    Var h = autodiff::Relu(autodiff::MatMul(inputs, w1) + b1);
    h = autodiff::Relu(autodiff::MatMul(h, w2) + b2);
    return autodiff::Mse(autodiff::MatMul(h, w3) + b3, targets);
  };
  const bool compiled = state.range(3) != 0;
  autodiff::CompiledGraph::Options options;
  options.fuse_elementwise = state.range(3) == 2;
  auto graph = autodiff::CompiledGraph::Trace(
      [&](const std::vector<Var>& traced) {
        return std::vector<Var>{loss_of(traced[0], traced[1])};
      },
      {x.shape(), y.shape()}, options);
  graph.input(0).CopyFrom(x.value());
  graph.input(1).CopyFrom(y.value());
  int64_t allocations = 0;
  for (auto _ : state) {
    const int64_t before = HeapAllocations();
    if (compiled) {
      graph.Forward();
      graph.Backward();
    } else {
      adam.ZeroGrad();
      loss_of(x, y).Backward();
    }
    adam.Step();
    allocations += HeapAllocations() - before;
    benchmark::DoNotOptimize(w1.value().data());
  }
  state.counters["heap_allocs_per_step"] =
      static_cast<double>(allocations) / static_cast<double>(state.iterations());
  const double flops = 2.0 * 3 * batch * (in * hidden + hidden * hidden + hidden);
  state.counters["GFLOP/s"] =
      benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["sys_allocs"] =
      static_cast<double>(tensor::GetAllocatorStats().system_allocations);
  state.SetItemsProcessed(state.iterations());
}
// args: batch, input width, hidden width, mode (0 = eager, 1 = traced once and replayed,
// 2 = replayed with elementwise fusion); at batch 4096 each activation (4 MiB) is beyond L2,
// the case fusion is for: 2026-12-12 it measured 65.5 vs 65.7 steps/s, no gain there either
BENCHMARK(BM_MlpTrainStep)
    ->Args({240, 30, 256, 0})
    ->Args({240, 30, 256, 1})
    ->Args({240, 30, 256, 2})
    ->Args({240, 6, 256, 0})
    ->Args({240, 6, 256, 1})
    ->Args({4096, 30, 256, 1})
    ->Args({4096, 30, 256, 2});

}  // namespace
}  // namespace ctxrl::nn
