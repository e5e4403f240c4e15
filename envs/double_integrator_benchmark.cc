// Single-env step throughput of DI and DI-friction (resets every 100 steps are included).
#include <memory>
#include <vector>

#include "benchmark/benchmark.h"
#include "envs/double_integrator.h"
#include "envs/env.h"

namespace ctxrl::envs {
namespace {

void RunSteps(benchmark::State& state, Env& env) {
  // a fixed cycle of in-bounds actions, so the loop measures the env, not an RNG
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

void BM_DoubleIntegratorStep(benchmark::State& state) {
  DoubleIntegrator env(DoubleIntegrator::Variant::kFrictionless);
  RunSteps(state, env);
}
BENCHMARK(BM_DoubleIntegratorStep);

void BM_DoubleIntegratorStep_Friction(benchmark::State& state) {
  DoubleIntegrator env(DoubleIntegrator::Variant::kFriction);
  RunSteps(state, env);
}
BENCHMARK(BM_DoubleIntegratorStep_Friction);

}  // namespace
}  // namespace ctxrl::envs
