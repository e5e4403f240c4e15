// Hypernetwork + per-sample adapter throughput at the DMA*-SH shapes: batch 240, z ∈ R⁸ →
// 64 → 64 → 16 672 generated numbers, applied to a 256-wide trunk activation h as
// h ← ReLU(h + A(h)), forward and backward into the hypernetwork and h.
//   BM_HyperAdapterForwardBackward: one consumer (the dynamics model's trunk), on the
//     factored weights (nn/internal/generated_adapter.h); _Materialized: on the formed weights,
//     as the peer does. Peer: `bench/run_peer.sh nn/hypernetwork_benchmark_peer.py` (--factored
//     writes the factored form in torch ops). Figures: docs/benchmarks_log.md.
//   BM_HyperAdapterShared: the DMA*-SH pattern — the forward model back-propagates into the
//     hypernetwork; three more consumers (actor, Q1, Q2) use the weights formed once without a
//     gradient path.
//   BM_FormAdapterWeights: the consumers' weights formed without a gradient path, W2
//     transposed (FormAdapterWeights), for 20 rows (acting on DI's 20 envs), 200 (an
//     evaluation's 20 contexts x 10 episodes side by side) and 240 (a replay batch);
//     _TwoThreads with two GEMM threads (run with taskset -c 0,1).
#include <vector>

#include "autodiff/ops/ops.h"
#include "base/rng.h"
#include "benchmark/benchmark.h"
#include "nn/adapter.h"
#include "nn/hypernetwork.h"
#include "tensor/gemm.h"
#include "tensor/gemm_counters.h"
#include "tensor/random.h"

namespace ctxrl::nn {
namespace {

using autodiff::Var;

// `factored`: ApplyAdapter on HyperNetwork::Factored (the default for a consumer that trains
// the hypernetwork), else on the materialised weights (as the peer does with torch.bmm).
void HyperAdapterForwardBackward(benchmark::State& state, bool factored) {
  const int64_t batch = state.range(0), features = 256, bottleneck = 32;
  Rng rng(0);
  const HyperNetwork hnet(8, AdapterParameterShapes(features, bottleneck), rng);
  const Var z = Var::Parameter(tensor::RandomNormal<float>({batch, 8}, rng));
  const Var h = Var::Parameter(tensor::RandomNormal<float>({batch, features}, rng));
  const int64_t flops_before = tensor::GemmFlopsOnThisThread();
  for (auto _ : state) {
    hnet.parameters().ZeroGrad();
    z.ZeroGrad();
    h.ZeroGrad();
    const Var y = factored ? ApplyAdapter(h, hnet.Factored(z)) : ApplyAdapter(h, hnet.Forward(z));
    autodiff::Sum(y).Backward();
    benchmark::DoNotOptimize(z.grad().data());
  }
  state.SetItemsProcessed(state.iterations());
  tensor::SetGemmCounters(state, flops_before);
}

void BM_HyperAdapterForwardBackward(benchmark::State& state) {
  HyperAdapterForwardBackward(state, /*factored=*/true);
}
BENCHMARK(BM_HyperAdapterForwardBackward)->Arg(240)->Unit(benchmark::kMillisecond);

void BM_HyperAdapterForwardBackward_Materialized(benchmark::State& state) {
  HyperAdapterForwardBackward(state, /*factored=*/false);
}
BENCHMARK(BM_HyperAdapterForwardBackward_Materialized)->Arg(240)->Unit(benchmark::kMillisecond);

// The same with each large product split across two threads (run with taskset -c 0,1).
void BM_HyperAdapterForwardBackward_TwoThreads(benchmark::State& state) {
  tensor::SetGemmThreads(2);
  HyperAdapterForwardBackward(state, /*factored=*/true);
  tensor::SetGemmThreads(1);
}
BENCHMARK(BM_HyperAdapterForwardBackward_TwoThreads)
    ->Arg(240)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_HyperAdapterForwardBackward_Materialized_TwoThreads(benchmark::State& state) {
  tensor::SetGemmThreads(2);
  HyperAdapterForwardBackward(state, /*factored=*/false);
  tensor::SetGemmThreads(1);
}
BENCHMARK(BM_HyperAdapterForwardBackward_Materialized_TwoThreads)
    ->Arg(240)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_HyperAdapterShared(benchmark::State& state) {
  const int64_t batch = state.range(0), features = 256, bottleneck = 32;
  Rng rng(0);
  const HyperNetwork hnet(8, AdapterParameterShapes(features, bottleneck), rng);
  const Var z = Var::Parameter(tensor::RandomNormal<float>({batch, 8}, rng));
  std::vector<Var> hs;
  for (int i = 0; i < 4; ++i)
    hs.push_back(Var::Parameter(tensor::RandomNormal<float>({batch, features}, rng)));
  const int64_t flops_before = tensor::GemmFlopsOnThisThread();
  for (auto _ : state) {
    hnet.parameters().ZeroGrad();
    // the trained consumer on the factored form; the others read the weights formed once
    // without a gradient path
    autodiff::Sum(ApplyAdapter(hs[0], hnet.Factored(z))).Backward();
    GeneratedWeights<float> shared;
    {
      autodiff::NoGradScope no_grad;
      shared = hnet.Forward(z);
    }
    for (int i = 1; i < 4; ++i) {
      hs[static_cast<size_t>(i)].ZeroGrad();
      autodiff::Sum(ApplyAdapter(hs[static_cast<size_t>(i)], shared)).Backward();
    }
    benchmark::DoNotOptimize(hs[3].grad().data());
  }
  state.SetItemsProcessed(state.iterations());
  tensor::SetGemmCounters(state, flops_before);
}
BENCHMARK(BM_HyperAdapterShared)->Arg(240)->Unit(benchmark::kMillisecond);

void FormAdapterWeightsRows(benchmark::State& state) {
  const int64_t batch = state.range(0);
  Rng rng(0);
  const HyperNetwork hnet(8, AdapterParameterShapes(256, 32), rng);
  const Var z = Var::Constant(tensor::RandomNormal<float>({batch, 8}, rng));
  autodiff::NoGradScope no_grad;
  const int64_t flops_before = tensor::GemmFlopsOnThisThread();
  for (auto _ : state) {
    const GeneratedWeights<float> formed = FormAdapterWeights(hnet.Factored(z));
    benchmark::DoNotOptimize(formed.tensors[2].value().data());
  }
  state.SetItemsProcessed(state.iterations());
  tensor::SetGemmCounters(state, flops_before);
}
void BM_FormAdapterWeights(benchmark::State& state) { FormAdapterWeightsRows(state); }
BENCHMARK(BM_FormAdapterWeights)->Arg(20)->Arg(200)->Arg(240)->Unit(benchmark::kMicrosecond);

void BM_FormAdapterWeights_TwoThreads(benchmark::State& state) {
  tensor::SetGemmThreads(2);
  FormAdapterWeightsRows(state);
  tensor::SetGemmThreads(1);
}
BENCHMARK(BM_FormAdapterWeights_TwoThreads)
    ->Arg(20)
    ->Arg(200)
    ->Arg(240)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

}  // namespace
}  // namespace ctxrl::nn
