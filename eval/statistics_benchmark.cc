// Bootstrap cost at the paper's scale: 10 seeds x 6 envs = 60 scores, 5000 replicates.
#include <cstdint>

#include "base/rng.h"
#include "benchmark/benchmark.h"
#include "eval/statistics.h"

namespace ctxrl::eval {
namespace {

ScoreMatrix RandomScores(int runs, int tasks) {
  ScoreMatrix scores(runs, tasks);
  Rng rng(1);
  for (Eigen::Index i = 0; i < scores.size(); ++i) scores.data()[i] = rng.UniformDouble();
  return scores;
}

void BM_StratifiedBootstrapIqm(benchmark::State& state) {
  const ScoreMatrix scores = RandomScores(10, 6);
  BootstrapOptions options;
  options.reps = static_cast<int>(state.range(0));
  for (auto _ : state) {
    IntervalEstimate ci = StratifiedBootstrapCi(scores, Iqm, options);
    benchmark::DoNotOptimize(ci);
  }
  state.SetItemsProcessed(state.iterations() * options.reps);
}
BENCHMARK(BM_StratifiedBootstrapIqm)->Arg(5000)->Unit(benchmark::kMillisecond);

void BM_ProbabilityOfImprovementCi(benchmark::State& state) {
  const ScoreMatrix x = RandomScores(10, 6);
  const ScoreMatrix y = RandomScores(10, 6) * 0.9;
  BootstrapOptions options;
  options.reps = static_cast<int>(state.range(0));
  for (auto _ : state) {
    IntervalEstimate ci = ProbabilityOfImprovementCi(x, y, options);
    benchmark::DoNotOptimize(ci);
  }
  state.SetItemsProcessed(state.iterations() * options.reps);
}
BENCHMARK(BM_ProbabilityOfImprovementCi)->Arg(5000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ctxrl::eval
