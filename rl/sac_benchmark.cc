// SAC update throughput at the paper's batch (240 = 12 per context x 20) and end-to-end
// training throughput, in wall-clock time (UseRealTime, as the peer's "ups"; on a shared
// machine compare CPU time too: the peer prints cpu_s). Compare with the PyTorch peer in the
// same run:
//   taskset -c 1 bazel-bin/rl/sac_benchmark
//   taskset -c 1 bench/run_peer.sh contextual/method_update_benchmark_peer.py --method dr
#include <cstdint>

#include "base/heap_counter.h"
#include "base/rng.h"
#include "benchmark/benchmark.h"
#include "rl/replay_buffer.h"
#include "rl/sac.h"
#include "rl/sac_config.pb.h"
#include "rl/trainer.h"
#include "tensor/gemm.h"
#include "tensor/gemm_counters.h"
#include "tensor/random.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {
namespace {

TransitionBatch RandomBatch(int64_t b, int obs, int act, Rng& rng) {
  TransitionBatch batch;
  batch.observations = tensor::RandomNormal<float>({b, obs}, rng);
  batch.actions = tensor::RandomUniform<float>({b, act}, rng, -1, 1);
  batch.rewards = tensor::RandomUniform<float>({b, 1}, rng, 0, 1);
  batch.next_observations = tensor::RandomNormal<float>({b, obs}, rng);
  batch.discounts = tensor::Tensor::Full({b, 1}, 1.0f);
  batch.context_indices.assign(b, 0);
  return batch;
}

// Updates of a SacLearner on a fixed batch, with the given policy_frequency, compiled (the
// default) or eager.
void RunSacUpdates(benchmark::State& state, int policy_frequency, bool compiled = true,
                   int gemm_threads = 1) {
  tensor::SetGemmThreads(gemm_threads);
  const int obs = static_cast<int>(state.range(0)), act = static_cast<int>(state.range(1));
  const int64_t batch_size = state.range(2);
  SacConfig config;
  config.set_policy_frequency(policy_frequency);
  SacDimensions dims;
  dims.observation_dim = obs;
  dims.action_dim = act;
  dims.action_minimum.assign(act, -1.0);
  dims.action_maximum.assign(act, 1.0);
  SacLearner learner(config, dims, nullptr, 0, compiled);
  Rng rng(1);
  const TransitionBatch batch = RandomBatch(batch_size, obs, act, rng);
  // two warm-up updates (one with and one without the actor steps) trace the compiled losses
  for (int i = 0; i < 2; ++i) {
    if (!learner.Update(batch).ok()) state.SkipWithError("warm-up update failed");
  }
  const int64_t flops_before = tensor::GemmFlopsOnThisThread();
  const int64_t allocations_before = HeapAllocations();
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
  state.counters["heap_allocs/update"] =
      static_cast<double>(HeapAllocations() - allocations_before) /
      static_cast<double>(state.iterations());
  tensor::SetGemmThreads(1);
}

// The paper's schedule (critic step every update; two actor and two temperature steps every
// second update; Polyak): items/s = updates/s, on average one actor step per update, as in the
// peer's update.
// args: obs, act, batch
#define CTXRL_SAC_UPDATE_SHAPES \
  ->Args({4, 2, 240})->Args({24, 6, 240})->Unit(benchmark::kMillisecond)->UseRealTime()

void BM_SacUpdate(benchmark::State& state) { RunSacUpdates(state, /*policy_frequency=*/2); }
BENCHMARK(BM_SacUpdate) CTXRL_SAC_UPDATE_SHAPES;

void BM_SacUpdate_Eager(benchmark::State& state) {
  RunSacUpdates(state, /*policy_frequency=*/2, /*compiled=*/false);
}
BENCHMARK(BM_SacUpdate_Eager) CTXRL_SAC_UPDATE_SHAPES;

// The same split across two threads (run with both cores: taskset -c 0,1).
void BM_SacUpdate_TwoThreads(benchmark::State& state) {
  RunSacUpdates(state, /*policy_frequency=*/2, /*compiled=*/true, /*gemm_threads=*/2);
}
BENCHMARK(BM_SacUpdate_TwoThreads) CTXRL_SAC_UPDATE_SHAPES;

// policy_frequency 1: every update is critic + 1 actor + 1 temperature step + Polyak, exactly
// the peer's "update".
void BM_SacUpdate_PeerShape(benchmark::State& state) {
  RunSacUpdates(state, /*policy_frequency=*/1);
}
BENCHMARK(BM_SacUpdate_PeerShape) CTXRL_SAC_UPDATE_SHAPES;

// End-to-end: the whole training loop on 20 training contexts (random steps, acting, storing,
// sampling, updating; evaluation only at the start and end, one episode of the 20 training
// contexts). items/s = vector steps per second.
void BM_TrainEndToEnd(benchmark::State& state, const char* env, int64_t steps) {
  TrainerOptions options;
  options.env = env;
  options.schedule.set_learning_starts(steps / 4);
  options.schedule.set_total_steps(steps);
  options.evaluation.set_every(steps);
  options.evaluation.set_episodes(1);
  options.evaluate_eval_sets = false;
  options.show_progress = false;
  for (auto _ : state) {
    auto result = Train(options);
    if (!result.ok()) {
      state.SkipWithError(std::string(result.status().message()).c_str());
      break;
    }
    benchmark::DoNotOptimize(result->evaluations_size());
  }
  state.SetItemsProcessed(state.iterations() * (steps + steps / 4));
}
BENCHMARK_CAPTURE(BM_TrainEndToEnd, di, "di", 2000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_TrainEndToEnd, cartpole, "cartpole", 2000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace ctxrl::rl
