// File: rl/replay_buffer.h
//
// The multi-context replay buffer (docs/protocol.md): one ring per
// training context, each holding whole episodes, so that every stored transition can be
// returned together with its context window, the K transitions *before* it in its episode.
//
// Layout of one context's ring. An episode is stored as K prefix slots followed by its
// transitions:
//
//   [ p_0 … p_{K-1} | t_0 t_1 … t_{T-1} ] [ p_0 … | t_0 … ] …
//
// The prefix is the episode's warm-up rollout (docs/decisions.md: a K-step rollout in the same
// context before the episode) or, without one, K padding tokens (the first observation as
// both obs and next_obs, zero action, zero reward: DMASH's deque initialisation). The window
// of t_i is then the K slots before it, which always lie inside its own episode's record: it
// never contains t_i itself and never reaches into an earlier episode. Prefix slots are never
// sampled. K = 0 (domain randomisation) stores no prefix and returns no windows.
//
// When a ring is full, the oldest slots are overwritten; a transition whose window was
// (partly) overwritten is no longer sampled.
//
// Sampling is stratified: `Sample(batch_per_context, rng)` draws batch_per_context transitions
// uniformly (with replacement) from each context, contexts in order, so row
// c * batch_per_context + j comes from context c. Everything is float32, as the learner.
//
//   ReplayBufferOptions options;  // num_contexts 20, capacity 50 000 per context
//   options.observation_dim = 4;
//   options.action_dim = 2;
//   MultiContextReplayBuffer buffer(options);
//   buffer.StartEpisode(c, first_observation);
//   buffer.Add(c, {obs, action, reward, next_obs, discount});
//   TransitionBatch batch = buffer.Sample(/*batch_per_context=*/12, rng);
//
// What an acting policy conditions on (the window before the next step of each env instance)
// is rl/acting_windows.h's, for training and evaluation envs alike.
#ifndef CTXRL_RL_REPLAY_BUFFER_H_
#define CTXRL_RL_REPLAY_BUFFER_H_

#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "base/rng.h"
#include "rl/replay_state.pb.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {

struct ReplayBufferOptions {
  int num_contexts = 20;
  // Slots per context ring (prefix slots included). REQUIRES: > window.
  int64_t capacity_per_context = 50'000;
  int observation_dim = 0;
  int action_dim = 0;
  // K, the number of previous transitions returned with each sample; 0 for none.
  int window = 0;
  // The true context of each ring, [num_contexts][context_dim] (the env's explicit context,
  // envs::ContextVector), returned with every sample; empty for none (context_dim 0).
  std::vector<std::vector<double>> contexts;
};

// One transition s --a--> s' with reward r. `discount` is the env's: 0 at a true terminal
// state, 1 otherwise (time-limit truncation bootstraps, docs/decisions.md).
struct TransitionView {
  absl::Span<const double> observation;  // [observation_dim]
  absl::Span<const double> action;       // [action_dim]
  double reward = 0.0;
  absl::Span<const double> next_observation;  // [observation_dim]
  double discount = 1.0;
  // The first transition of an episode: its observation is an env reset's (recurrent agents
  // reset their state there). The first padding token of a window counts as one too.
  bool first = false;
};

// B transitions and (if window > 0) their windows, as float32 tensors.
struct TransitionBatch {
  tensor::Tensor observations;       // [B, observation_dim]
  tensor::Tensor actions;            // [B, action_dim]
  tensor::Tensor rewards;            // [B, 1]
  tensor::Tensor next_observations;  // [B, observation_dim]
  tensor::Tensor discounts;          // [B, 1]; 0 terminal, 1 otherwise
  tensor::Tensor firsts;             // [B, 1]; 1 for an episode's first transition, else 0
  std::vector<int> context_indices;  // [B], the ring (training context instance) of each row
  // The true context of each row, [B, context_dim] (raw values, Table 1's parameter order);
  // undefined when there is none. When acting or evaluating, the context of each env instance.
  tensor::Tensor contexts;
  // The K transitions before each row's, oldest first; undefined when window == 0.
  tensor::Tensor window_observations;       // [B, K, observation_dim]
  tensor::Tensor window_actions;            // [B, K, action_dim]
  tensor::Tensor window_rewards;            // [B, K, 1]
  tensor::Tensor window_next_observations;  // [B, K, observation_dim]
  tensor::Tensor window_firsts;             // [B, K, 1]; TransitionView::first of each token
  int64_t size() const { return observations.defined() ? observations.dim(0) : 0; }
};

class MultiContextReplayBuffer {
 public:
  // REQUIRES: num_contexts >= 1, observation_dim >= 1, action_dim >= 1, window >= 0,
  // capacity_per_context > window; contexts empty or num_contexts rows of one width.
  explicit MultiContextReplayBuffer(const ReplayBufferOptions& options);
  // The same, for a buffer sized by the user: ResourceExhausted naming the bytes needed (and
  // the options that set them) if its storage cannot be allocated.
  static absl::StatusOr<std::unique_ptr<MultiContextReplayBuffer>> Create(
      const ReplayBufferOptions& options);

  const ReplayBufferOptions& options() const { return options_; }

  // Starts a new episode in `context` with K padding prefix slots built from
  // `first_observation` [observation_dim]. REQUIRES: 0 <= context < num_contexts.
  void StartEpisode(int context, absl::Span<const double> first_observation);
  // Starts a new episode whose prefix is `warm_up`, exactly K transitions (the warm-up
  // rollout in the same context, oldest first). REQUIRES: warm_up.size() == window.
  void StartEpisode(int context, const std::vector<TransitionView>& warm_up);

  // Appends a transition to the current episode of `context`. REQUIRES: StartEpisode was
  // called for `context`; the spans have the declared sizes.
  void Add(int context, const TransitionView& transition);

  // Transitions of `context` that can be sampled now (stored, not prefix, window intact).
  int64_t NumSampleable(int context) const;
  // True if every context has at least one sampleable transition.
  bool CanSample() const;

  // batch_per_context transitions from each context (B = num_contexts * batch_per_context),
  // uniformly with replacement, drawn from `rng` alone: the same buffer contents and rng state
  // give the same batch. REQUIRES: CanSample(), batch_per_context >= 1.
  TransitionBatch Sample(int batch_per_context, Rng& rng) const;

  // The buffer's contents (every ring's written slots, counters and live transitions), and
  // back: Restore, on a buffer made with the same options, leaves it as it was, so that it
  // samples the same batches. InvalidArgument, naming the ring and the field, for a state that
  // does not fit these options (nothing is changed then).
  void SaveState(ReplayBufferState* state) const;
  absl::Status RestoreState(const ReplayBufferState& state);


 private:
  struct Ring {
    std::vector<float> observations;       // [capacity, observation_dim]
    std::vector<float> actions;            // [capacity, action_dim]
    std::vector<float> rewards;            // [capacity]
    std::vector<float> next_observations;  // [capacity, observation_dim]
    std::vector<float> discounts;          // [capacity]
    std::vector<float> firsts;             // [capacity]: 1 for TransitionView::first
    int64_t written = 0;                   // slots ever written (absolute index of the next)
    std::deque<int64_t> transitions;       // absolute indices of live non-prefix slots, sorted
    bool started = false;
  };
  // Writes one slot (prefix or transition) at the ring's next position.
  void Write(Ring& ring, const TransitionView& slot, bool is_transition);
  // Oldest absolute index still stored.
  int64_t Oldest(const Ring& ring) const;
  // Copies slot `absolute` of `ring` to the given rows (obs/next_obs [observation_dim],
  // act [action_dim], rew, first and disc one value; disc may be null).
  void CopySlot(const Ring& ring, int64_t absolute, float* obs, float* act, float* rew,
                float* next_obs, float* first, float* disc) const;

  ReplayBufferOptions options_;
  std::vector<Ring> rings_;  // [num_contexts]
};

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_REPLAY_BUFFER_H_
