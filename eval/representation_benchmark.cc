// t-SNE at Fig. 3's scale (a few thousand z samples of dimension 8) and the linear probe.
#include <vector>

#include "Eigen/Core"
#include "base/rng.h"
#include "benchmark/benchmark.h"
#include "eval/representation.h"

namespace ctxrl::eval {
namespace {

// Ten Gaussian clusters in 8-D, like z for ten contexts.
Eigen::MatrixXd ClusteredPoints(int n) {
  Rng rng(7);
  Eigen::MatrixXd centres(10, 8);
  for (Eigen::Index i = 0; i < centres.size(); ++i) centres.data()[i] = 3.0 * rng.Normal();
  Eigen::MatrixXd points(n, 8);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < 8; ++d) points(i, d) = centres(i % 10, d) + rng.Normal();
  }
  return points;
}

void BM_Tsne(benchmark::State& state) {
  const Eigen::MatrixXd points = ClusteredPoints(static_cast<int>(state.range(0)));
  TsneOptions options;
  options.num_threads = static_cast<int>(state.range(1));
  // range(2) == 0: affinities only (binary search for the bandwidths), no descent
  if (state.range(2) == 0) options.iterations = options.exaggeration_iterations = 0;
  for (auto _ : state) {
    auto embedding = Tsne(points, options);
    if (!embedding.ok()) {
      state.SkipWithError(embedding.status().ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(*embedding);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Tsne)
    ->ArgNames({"points", "threads", "descent"})
    ->Args({1000, 2, 1})
    ->Args({5000, 2, 0})
    ->Args({5000, 1, 1})
    ->Args({5000, 2, 1})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

void BM_LinearProbe(benchmark::State& state) {
  const Eigen::MatrixXd z = ClusteredPoints(static_cast<int>(state.range(0)));
  const Eigen::MatrixXd context = z.leftCols(2) * 0.5;
  for (auto _ : state) {
    auto probe = LinearProbeR2(z, context);
    benchmark::DoNotOptimize(probe);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_LinearProbe)->Arg(5000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ctxrl::eval
