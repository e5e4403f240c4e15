// File: rl/amago/sequence_inputs.h
//
// What the backbone reads, built from the trainer's transitions. A replay row
// (MultiContextReplayBuffer::Sample) holds K window tokens and the sampled transition: K + 1
// consecutive transitions j = 0..K, token j = (s_j, a_j, r_j, s'_j, first_j), the sampled one
// last. AMAGO's per-timestep input is [o_t, r_{t-1}, a_{t-1}] (amago/hindsight.py
// Timestep.as_input: the previous reward and action, zeros after a reset), so the sequence has
// K + 2 steps:
//   step p <= K:  [s_p, r_{p-1}, a_{p-1}]   (zeros for p = 0 and where first_p: an episode start)
//   step K + 1:   [s'_K, r_K, a_K]          (the sampled transition's next state, for its target)
// and the GRU state is zeroed before every step p with first_p. Transition j's critic reads step
// j, its TD target step j + 1.
//
// Simplification (docs/methods.md, "Amago"): AMAGO samples windows from whole trajectory files
// and carries the previous action of a window's first step; here the token before the window is
// not stored, so step 0 starts from zeros, when acting as in training.
//
// Which transitions a replay row trains on: those of the sampled transition's own episode (no
// episode start after them up to K). Earlier tokens — the episode's warm-up rollout or its
// padding — feed no valid step once the state is reset at the episode's start, and the warm-up's
// last TD target would cross the reset; they are masked out, as AMAGO masks padding.
//
// Acting on the window of the K transitions before the current step (rl/acting_windows.h) gives
// K + 1 steps: the tokens as above and the current observation last. The trainer does not flag
// an acting step as an episode's first; it is one exactly when the current observation is not
// the last token's s' (after a reset, the warm-up's last state differs from the new first one)
// or the last token is padding (s = s', zero action and reward: the window of an episode's first
// step without warm-up).
#ifndef CTXRL_RL_AMAGO_SEQUENCE_INPUTS_H_
#define CTXRL_RL_AMAGO_SEQUENCE_INPUTS_H_

#include <vector>

#include "rl/replay_buffer.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {

// The env's action bounds as an affine map from AMAGO's normalised actions in [-1, 1]:
// env = normalised * scale + bias.
struct ActionScaling {
  std::vector<float> scale;  // [A], (max - min) / 2
  std::vector<float> bias;   // [A], (max + min) / 2
  // REQUIRES: equal sizes >= 1, minimum < maximum.
  static ActionScaling FromBounds(const std::vector<double>& minimum,
                                  const std::vector<double>& maximum);
  int action_dim() const { return static_cast<int>(scale.size()); }
  float Normalize(float env_action, int j) const { return (env_action - bias[j]) / scale[j]; }
};

// Input width of a step: observation, previous reward, previous action.
inline int StepInputDim(int observation_dim, int action_dim) {
  return observation_dim + 1 + action_dim;
}

// One replay batch of B rows and window K as sequences; transitions are row-major (row b's
// transition j at b * (K + 1) + j).
struct ReplaySequences {
  tensor::Tensor inputs;       // [B, K + 2, o + 1 + A], raw values, actions normalised
  tensor::Tensor keep;         // [B, K + 2, 1], 0 before a step that starts an episode
  tensor::Tensor actions;      // [B * (K + 1), A], a_j normalised
  tensor::Tensor rewards;      // [B * (K + 1)], r_j (raw)
  tensor::Tensor discounts;    // [B * (K + 1)], 1 inside the episode, the stored d for j = K
  tensor::Tensor valid;        // [B * (K + 1)], 1 for the transitions the losses use
  tensor::Tensor step_valid;   // [B * (K + 2)], the steps the input norm's statistics use
};

// REQUIRES: batch windows of K >= 1 tokens with window_firsts and firsts, shapes as
// TransitionBatch documents (CHECK-fails naming them).
ReplaySequences MakeReplaySequences(const TransitionBatch& batch, const ActionScaling& scaling);

// The acting inputs of N env instances as sequences of K + 1 steps.
struct ActingSequences {
  tensor::Tensor inputs;     // [N, K + 1, o + 1 + A]
  tensor::Tensor keep;       // [N, K + 1, 1]
  std::vector<char> starts;  // [N], 1 when the current step is the first of an episode
};

// REQUIRES: observations [N, o] and windows of K >= 1 tokens (window_firsts included).
ActingSequences MakeActingSequences(const TransitionBatch& inputs, const ActionScaling& scaling);

}  // namespace ctxrl::rl::amago

#endif  // CTXRL_RL_AMAGO_SEQUENCE_INPUTS_H_
