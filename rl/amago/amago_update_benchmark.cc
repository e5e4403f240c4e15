// One Amago update and one acting step at the paper's shapes, through the real agent as the
// trainer runs it: 20 replay sequences per update (one per training context) of K + 1
// transitions, the preset's networks (AmagoConfig defaults: GRU 2 x 256, 4 critics x 7
// discounts x 128 bins), and acting for the 20 training envs. items/s = updates/s (or acting
// steps/s), wall-clock time, as the peer's "ups".
//   DI        obs 4, act 2, K = 24   (Args {0, threads})
//   cartpole  obs 5, act 1, K = 128  (Args {1, threads})
// The third argument picks the agent: 0 the paper's (AmagoConfig's defaults), 1 the reduced
// one of rl/amago/presets/amago2_reduced.pbtxt (read from the working directory: run it from
// the workspace root or through bazel run).
// Compare with the PyTorch peer written the same way, in the same run, on the same core:
//   taskset -c 0 bazel-bin/rl/amago/amago_update_benchmark --benchmark_filter='/1$'
//   taskset -c 0 bench/run_peer.sh rl/amago/amago_update_benchmark_peer.py --env di
// (two threads: taskset -c 0,1, the /2 arguments and the peer's --threads 2).
#include <memory>
#include <string>
#include <vector>

#include "base/file_io.h"
#include "base/rng.h"
#include "benchmark/benchmark.h"
#include "rl/agent.h"
#include "rl/amago/amago_agent.h"
#include "rl/amago/amago_config.h"
#include "rl/amago/amago_config.pb.h"
#include "rl/replay_buffer.h"
#include "tensor/gemm.h"
#include "tensor/gemm_counters.h"
#include "tensor/random.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {
namespace {

constexpr int kSequences = 20;

struct Shapes {
  const char* env;
  int observation_dim, action_dim;
};
constexpr Shapes kShapes[] = {{"di", 4, 2}, {"cartpole", 5, 1}};

AgentEnvironment Environment(const Shapes& shapes) {
  AgentEnvironment environment;
  environment.env = shapes.env;
  environment.observation_dim = shapes.observation_dim;
  environment.action_dim = shapes.action_dim;
  environment.action_minimum.assign(shapes.action_dim, -1.0);
  environment.action_maximum.assign(shapes.action_dim, 1.0);
  return environment;
}

// A replay-shaped batch of `rows` sequences with windows of k tokens; every fourth row's
// episode starts inside its window, as early transitions of an episode do.
TransitionBatch Batch(const Shapes& shapes, int k, Rng& rng) {
  const int64_t b = kSequences, o = shapes.observation_dim, a = shapes.action_dim;
  TransitionBatch batch;
  batch.observations = tensor::RandomNormal<float>({b, o}, rng);
  batch.actions = tensor::RandomUniform<float>({b, a}, rng, -1, 1);
  batch.rewards = tensor::RandomUniform<float>({b, 1}, rng, 0, 1);
  batch.next_observations = tensor::RandomNormal<float>({b, o}, rng);
  batch.discounts = tensor::Tensor::Full({b, 1}, 1.0f);
  batch.firsts = tensor::Tensor::Zeros({b, 1});
  batch.window_observations = tensor::RandomNormal<float>({b, k, o}, rng);
  batch.window_actions = tensor::RandomUniform<float>({b, k, a}, rng, -1, 1);
  batch.window_rewards = tensor::RandomUniform<float>({b, k, 1}, rng, 0, 1);
  batch.window_next_observations = tensor::RandomNormal<float>({b, k, o}, rng);
  batch.window_firsts = tensor::Tensor::Zeros({b, k, 1});
  for (int64_t i = 0; i < b; i += 4) batch.window_firsts[i * k + k / 2] = 1.0f;
  batch.context_indices.resize(b);
  for (int64_t i = 0; i < b; ++i) batch.context_indices[i] = static_cast<int>(i);
  return batch;
}

// Both benchmarks' arguments {shapes, GEMM threads, agent}: DI and cartpole at one and two
// threads for the paper's agent, and the reduced one (cartpole at one thread only), in ms.
void ShapesThreadsAgents(benchmark::internal::Benchmark* b) {
  for (int agent = 0; agent < 2; ++agent) {
    for (int shapes = 0; shapes < 2; ++shapes) {
      for (int threads = 1; threads <= 2; ++threads) {
        if (agent == 1 && shapes == 1 && threads == 2) continue;
        b->Args({shapes, threads, agent});
      }
    }
  }
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

// The agent of state.range(2): 0 the paper's, 1 the reduced preset.
absl::StatusOr<std::unique_ptr<AmagoAgent>> MakeAgent(const benchmark::State& state,
                                                      const Shapes& shapes) {
  AmagoConfig config;
  if (state.range(2) == 1) {
    absl::StatusOr<std::string> text = ReadFile("rl/amago/presets/amago2_reduced.pbtxt");
    if (!text.ok()) return text.status();
    absl::StatusOr<AmagoConfig> reduced = ParseAmagoConfig(*text);
    if (!reduced.ok()) return reduced.status();
    config = *reduced;
  }
  return AmagoAgent::Create(config, Environment(shapes));
}

// state.range(0): the shapes (0 DI, 1 cartpole); state.range(1): GEMM threads;
// state.range(2): the agent (MakeAgent).
void BM_AmagoUpdate(benchmark::State& state) {
  const Shapes& shapes = kShapes[state.range(0)];
  tensor::SetGemmThreads(static_cast<int>(state.range(1)));
  absl::StatusOr<std::unique_ptr<AmagoAgent>> agent = MakeAgent(state, shapes);
  if (!agent.ok()) {
    state.SkipWithError(std::string(agent.status().message()).c_str());
    return;
  }
  Rng rng(1);
  const TransitionBatch batch = Batch(shapes, (*agent)->window(), rng);
  // a warm-up update traces the compiled graphs
  if (!(*agent)->Update(batch).ok()) state.SkipWithError("warm-up update failed");
  const int64_t flops_before = tensor::GemmFlopsOnThisThread();
  for (auto _ : state) {
    absl::StatusOr<AmagoMetrics> metrics = (*agent)->UpdateWithMetrics(batch);
    if (!metrics.ok()) {
      state.SkipWithError(std::string(metrics.status().message()).c_str());
      break;
    }
    benchmark::DoNotOptimize(metrics->loss);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(shapes.env);
  tensor::SetGemmCounters(state, flops_before);
  tensor::SetGemmThreads(1);
}
BENCHMARK(BM_AmagoUpdate)->Apply(ShapesThreadsAgents);

// One stochastic acting step of the 20 training envs (the backbone over K + 1 steps); the
// arguments as BM_AmagoUpdate's.
void BM_AmagoAct(benchmark::State& state) {
  const Shapes& shapes = kShapes[state.range(0)];
  tensor::SetGemmThreads(static_cast<int>(state.range(1)));
  absl::StatusOr<std::unique_ptr<AmagoAgent>> agent = MakeAgent(state, shapes);
  if (!agent.ok()) {
    state.SkipWithError(std::string(agent.status().message()).c_str());
    return;
  }
  Rng rng(2);
  const TransitionBatch inputs = Batch(shapes, (*agent)->window(), rng);
  for (auto _ : state) {
    tensor::Tensor actions = (*agent)->Act(inputs, /*deterministic=*/false);
    benchmark::DoNotOptimize(actions.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(shapes.env);
  tensor::SetGemmThreads(1);
}
BENCHMARK(BM_AmagoAct)->Apply(ShapesThreadsAgents);

}  // namespace
}  // namespace ctxrl::rl::amago
