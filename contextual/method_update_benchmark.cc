// One SAC update of each registered method at the paper's shapes (DI: obs 4, act 2; batch 240
// = 12 rows of each of the 20 training contexts, windows of K = 24; the preset's networks),
// through the real learner and the method as the trainer runs them (the method's own dynamics
// step included): items/s = updates/s. Wall-clock time, as
// the peer's "ups". Compare with the PyTorch peer written the same way, in the same run:
//   taskset -c 1 bazel-bin/contextual/method_update_benchmark --benchmark_filter=/1$
//   taskset -c 1 bench/run_peer.sh contextual/method_update_benchmark_peer.py --method da
// (two threads: taskset -c 0,1, the benchmark's /2 arguments and the peer's --threads 2).
// Figures: docs/benchmarks_log.md.
#include <memory>
#include <string>
#include <vector>

#include "base/rng.h"
#include "benchmark/benchmark.h"
#include "contextual/method_config.pb.h"
#include "contextual/registry.h"
#include "envs/context_sets.h"
#include "rl/context_method.h"
#include "rl/replay_buffer.h"
#include "rl/sac.h"
#include "tensor/gemm.h"
#include "tensor/gemm_counters.h"
#include "tensor/random.h"

namespace ctxrl::contextual {
namespace {

constexpr int kObs = 4, kAct = 2, kContexts = 20, kPerContext = 12, kWindow = 24;

// A replay-shaped batch: 20 blocks of 12 rows, block c in DI's training context c.
rl::TransitionBatch DiBatch(Rng& rng) {
  const std::vector<envs::ContextRange> ranges = *envs::ContextRanges("di");
  const std::vector<envs::Context> train =
      *envs::MakeContextSet("di", envs::ContextSetKind::kTrain);
  const int64_t b = kContexts * kPerContext;
  rl::TransitionBatch batch;
  batch.observations = tensor::RandomNormal<float>({b, kObs}, rng);
  batch.actions = tensor::RandomUniform<float>({b, kAct}, rng, -1, 1);
  batch.rewards = tensor::RandomUniform<float>({b, 1}, rng, 0, 1);
  batch.next_observations = tensor::RandomNormal<float>({b, kObs}, rng);
  batch.discounts = tensor::Tensor::Full({b, 1}, 1.0f);
  batch.contexts = tensor::Tensor::Empty({b, 2});
  batch.context_indices.resize(b);
  for (int64_t i = 0; i < b; ++i) {
    const int c = static_cast<int>(i / kPerContext);
    const std::vector<double> values = envs::ContextVector(ranges, train[c]);
    batch.context_indices[i] = c;
    batch.contexts.at(i, 0) = static_cast<float>(values[0]);
    batch.contexts.at(i, 1) = static_cast<float>(values[1]);
  }
  // the windows of the inferred-context methods: DI's K = 24 previous transitions
  batch.window_observations = tensor::RandomNormal<float>({b, kWindow, kObs}, rng);
  batch.window_actions = tensor::RandomUniform<float>({b, kWindow, kAct}, rng, -1, 1);
  batch.window_rewards = tensor::RandomUniform<float>({b, kWindow, 1}, rng, 0, 1);
  batch.window_next_observations = tensor::RandomNormal<float>({b, kWindow, kObs}, rng, 0, 0.1);
  return batch;
}

// state.range(0): GEMM threads.
void BM_MethodUpdate(benchmark::State& state, const std::string& name) {
  tensor::SetGemmThreads(static_cast<int>(state.range(0)));
  const RunConfig preset = *MethodPreset(name);
  rl::SacConfig config = preset.method().sac();
  rl::MethodEnvironment environment;
  environment.env = "di";
  environment.observation_dim = kObs;
  environment.action_dim = kAct;
  environment.context = *envs::ContextRanges("di");
  environment.sac = config;
  environment.sac.add_hidden_sizes(256);
  environment.sac.add_hidden_sizes(256);
  absl::StatusOr<std::unique_ptr<rl::ContextMethod>> method =
      (*MakeMethodFactory(name, preset.method()))(environment);
  if (!method.ok()) {
    state.SkipWithError(std::string(method.status().message()).c_str());
    return;
  }
  rl::SacDimensions dims;
  dims.observation_dim = kObs;
  dims.action_dim = kAct;
  dims.action_minimum.assign(kAct, -1.0);
  dims.action_maximum.assign(kAct, 1.0);
  rl::SacLearner learner(config, dims, method->get(), 0);
  Rng rng(1);
  const rl::TransitionBatch batch = DiBatch(rng);
  // two warm-up updates (with and without the actor steps) trace the compiled losses
  for (int i = 0; i < 2; ++i) {
    if (!learner.Update(batch).ok()) state.SkipWithError("warm-up update failed");
  }
  const int64_t flops_before = tensor::GemmFlopsOnThisThread();
  for (auto _ : state) {
    auto metrics = learner.Update(batch);
    if (!metrics.ok()) {
      state.SkipWithError(std::string(metrics.status().message()).c_str());
      break;
    }
    benchmark::DoNotOptimize(metrics->critic_loss);
  }
  state.SetItemsProcessed(state.iterations());
  tensor::SetGemmCounters(state, flops_before);
  tensor::SetGemmThreads(1);
}

}  // namespace
}  // namespace ctxrl::contextual

// BM_MethodUpdate/<name>/<threads>/real_time for every registered context method
int main(int argc, char** argv) {
  for (const std::string& name : ctxrl::contextual::KnownMethods()) {
    benchmark::RegisterBenchmark(
        ("BM_MethodUpdate/" + name).c_str(),
        [name](benchmark::State& state) { ctxrl::contextual::BM_MethodUpdate(state, name); })
        ->Arg(1)
        ->Arg(2)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
