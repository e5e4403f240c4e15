// Stratified sampling from the multi-context replay buffer at the paper's batch (12 per
// context x 20 contexts), without windows (DR) and with K = 24 / 128 windows (DMA methods).
#include <cstdint>
#include <vector>

#include "base/rng.h"
#include "benchmark/benchmark.h"
#include "rl/replay_buffer.h"

namespace ctxrl::rl {
namespace {

// 20 contexts, each filled with `episodes` episodes of `length` steps.
MultiContextReplayBuffer MakeFilledBuffer(int obs_dim, int act_dim, int window, int length,
                                          int episodes) {
  ReplayBufferOptions options;
  options.num_contexts = 20;
  options.capacity_per_context = static_cast<int64_t>(episodes) * (length + window);
  options.observation_dim = obs_dim;
  options.action_dim = act_dim;
  options.window = window;
  MultiContextReplayBuffer buffer(options);
  Rng rng(0);
  std::vector<double> obs(obs_dim), next(obs_dim), act(act_dim);
  for (int c = 0; c < 20; ++c) {
    for (int e = 0; e < episodes; ++e) {
      for (double& v : obs) v = rng.Normal();
      buffer.StartEpisode(c, obs);
      for (int t = 0; t < length; ++t) {
        for (double& v : next) v = rng.Normal();
        for (double& v : act) v = rng.Uniform(-1, 1);
        buffer.Add(c, {obs, act, rng.UniformDouble(), next, 1.0});
        obs = next;
      }
    }
  }
  return buffer;
}

void BM_ReplayBufferSample(benchmark::State& state) {
  const int window = static_cast<int>(state.range(0));
  const MultiContextReplayBuffer buffer = MakeFilledBuffer(4, 2, window, 100, 50);
  Rng rng(1);
  for (auto _ : state) {
    TransitionBatch batch = buffer.Sample(/*batch_per_context=*/12, rng);
    benchmark::DoNotOptimize(batch.observations.data());
  }
  state.SetItemsProcessed(state.iterations() * 240);
}
BENCHMARK(BM_ReplayBufferSample)->Arg(0)->Arg(24)->Arg(128);

}  // namespace
}  // namespace ctxrl::rl
