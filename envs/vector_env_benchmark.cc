// VectorEnv throughput over a 20-instance training set, 1 vs 2 threads. Items are env steps
// (20 per vector step); resets at episode ends are included. Links the MuJoCo envs for the
// walker comparison.
#include <memory>
#include <string>
#include <vector>

#include "base/rng.h"
#include "benchmark/benchmark.h"
#include "envs/context_sets.h"
#include "envs/vector_env.h"

namespace ctxrl::envs {
namespace {

void RunVectorSteps(benchmark::State& state, const std::string& env_name) {
  const int threads = static_cast<int>(state.range(0));
  absl::StatusOr<std::unique_ptr<VectorEnv>> envs = VectorEnv::CreateForContextSet(
      env_name, ContextSetKind::kTrain, /*run_seed=*/0, VectorEnvOptions{threads});
  if (!envs.ok()) return state.SkipWithError(envs.status().ToString().c_str());
  VectorEnv& v = **envs;
  Rng rng(0);
  std::vector<std::vector<double>> actions(16);
  for (auto& a : actions) {
    a.resize(static_cast<size_t>(v.num_envs() * v.spec().action.dim));
    for (double& x : a) x = rng.Uniform(-1.0, 1.0);
  }
  if (!v.Reset().ok()) return state.SkipWithError("Reset failed");
  size_t k = 0;
  for (auto _ : state) {
    if (absl::Status s = v.Step(actions[k++ % actions.size()]); !s.ok()) {
      return state.SkipWithError(s.ToString().c_str());
    }
    benchmark::DoNotOptimize(v.timestep().observations.data());
    if (v.timestep().last() && !v.Reset().ok()) return state.SkipWithError("Reset failed");
  }
  state.SetItemsProcessed(state.iterations() * v.num_envs());
}

void BM_VectorEnvStep_Di(benchmark::State& state) { RunVectorSteps(state, "di"); }
BENCHMARK(BM_VectorEnvStep_Di)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime();

void BM_VectorEnvStep_Ode(benchmark::State& state) { RunVectorSteps(state, "ode"); }
BENCHMARK(BM_VectorEnvStep_Ode)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime();

// a MuJoCo env (10 substeps of mj_step per env step), where a step is costly enough for the
// second thread to pay for its hand-off
void BM_VectorEnvStep_Walker(benchmark::State& state) { RunVectorSteps(state, "walker"); }
BENCHMARK(BM_VectorEnvStep_Walker)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime();

}  // namespace
}  // namespace ctxrl::envs
