// Single-env step throughput of the ODE env (resets every 200 steps are included).
#include <vector>

#include "benchmark/benchmark.h"
#include "envs/env.h"
#include "envs/ode.h"

namespace ctxrl::envs {
namespace {

void BM_OdeStep(benchmark::State& state) {
  Ode env;
  if (!env.SetContext(Context{{{"c0", 2.0}, {"c1", -1.5}}}).ok()) {
    return state.SkipWithError("SetContext failed");
  }
  std::vector<std::vector<double>> actions;
  for (int i = 0; i < 64; ++i) actions.push_back({0.03 * i - 1.0, 1.0 - 0.025 * i});
  uint64_t seed = 0;
  if (!env.Reset(seed).ok()) return state.SkipWithError("Reset failed");
  size_t k = 0;
  for (auto _ : state) {
    absl::StatusOr<TimeStep> ts = env.Step(actions[k++ % actions.size()]);
    if (!ts.ok()) return state.SkipWithError(ts.status().ToString().c_str());
    benchmark::DoNotOptimize(ts->observation.data());
    if (ts->last() && !env.Reset(++seed).ok()) return state.SkipWithError("Reset failed");
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OdeStep);

}  // namespace
}  // namespace ctxrl::envs
