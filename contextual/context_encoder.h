// File: contextual/context_encoder.h
//
// The LSTM context encoder of the inferred-context methods (paper §4.1; docs/methods.md,
// "context encoder"): z_t from the window of the K transitions before t, each token
// (s, a, Δs = s' − s):
//
//   training   K tokens → a random subset of k = int(fraction·K) tokens in random order →
//              each token's s, a and Δs zeroed independently with probability p →
//   evaluation K tokens → the k evenly spaced ones (linspace(0, K − 1, k)), unmasked →
//   then       Linear(→ embedding, no bias) → input norm → LSTM → [h, c] (or h) →
//              Linear(→ z, no bias) → output norm                       (DMA, DMA*, DMA*-SH)
//              μ head, σ² = softplus(head) → z = μ + σ·ε in training, μ at evaluation (Pearl)
//
// The reference shuffles the window before taking a random subset in random order; the
// shuffle changes nothing a random subset does not already do, so the subset is drawn once.
// Masking before or after the subset is the same per token, so only the chosen tokens are
// drawn and masked. WindowNorm is the exception that needs every token: its statistics run
// over the whole (masked) window, and the subset is then taken by a one-hot selection product.
//
// All randomness is drawn by Inputs() from the caller's Rng into tensors; Forward() is a pure
// function of those tensors and the parameters, so a compiled loss replays it with new draws.
#ifndef CTXRL_CONTEXTUAL_CONTEXT_ENCODER_H_
#define CTXRL_CONTEXTUAL_CONTEXT_ENCODER_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "absl/types/span.h"
#include "autodiff/var.h"
#include "base/rng.h"
#include "contextual/method_config.pb.h"
#include "nn/linear.h"
#include "nn/lstm.h"
#include "nn/normalization.h"
#include "nn/parameter_set.h"
#include "rl/replay_buffer.h"
#include "tensor/tensor.h"

namespace ctxrl::contextual {

// KL(N(mean, variance) ‖ N(0, I)) = (σ² + μ² − 1 − log σ²) / 2 per dimension, averaged over
// batch and dimensions (DMA-Pearl's regulariser). mean, variance: [B, z]; returns [1].
autodiff::Var GaussianKlToStandardNormal(const autodiff::Var& mean, const autodiff::Var& variance);

class ContextEncoder {
 public:
  // An encoder for windows of `window` tokens of width 2·observation_dim + action_dim,
  // parameters drawn from `init` in pipeline order. REQUIRES: a validated config;
  // window >= 1 and int(subset_fraction · window) >= 1 (the method factory checks both).
  ContextEncoder(const EncoderConfig& config, int64_t observation_dim, int64_t action_dim,
                 int64_t window, Rng& init);

  // The encoder's inputs for the windows of `batch` (window_observations [B, K, o],
  // window_actions [B, K, a], window_next_observations [B, K, o]), in Forward's order:
  //   [B, k, token] the chosen tokens (per-token input norms), or
  //   [B, K, token] the masked window and [B, k, K] the one-hot choice (NORM_WINDOW_NORM);
  //   then, for a probabilistic encoder, [B, z] standard-normal noise (zeros at evaluation).
  // `training` selects the random subset and mask (drawn from `rng`, which evaluation leaves
  // alone). REQUIRES: window tensors of this encoder's K and widths (CHECK names them).
  std::vector<tensor::Tensor> Inputs(const rl::TransitionBatch& batch, bool training,
                                     Rng& rng) const;

  struct Encoding {
    autodiff::Var z;         // [B, z_dim]
    autodiff::Var mean;      // [B, z_dim], probabilistic only: μ
    autodiff::Var variance;  // [B, z_dim], probabilistic only: σ²
  };
  // z from Vars holding Inputs(…, training, …). REQUIRES: the inputs' shapes as Inputs gives.
  Encoding Forward(absl::Span<const autodiff::Var> inputs, bool training) const;

  // The tokens of `batch`'s windows, [B, K, 2o + a]: (s, a, s' − s) of each transition.
  static tensor::Tensor Tokens(const rl::TransitionBatch& batch);

  int64_t window() const { return window_; }
  int64_t subset() const { return subset_; }
  int64_t z_dim() const { return config_.z_dim(); }
  bool probabilistic() const { return config_.probabilistic(); }
  const nn::ParameterSet& parameters() const { return parameters_; }

 private:
  autodiff::Var Normalize(const autodiff::Var& x, Norm norm, const nn::LayerNorm* layer_norm) const;

  EncoderConfig config_;
  int64_t observation_dim_, action_dim_, window_, subset_;
  nn::Linear embedding_;
  std::unique_ptr<nn::LayerNorm> input_layer_norm_;
  std::unique_ptr<nn::WindowNorm> window_norm_;
  nn::Lstm lstm_;
  nn::Linear output_;  // z, or μ for a probabilistic encoder
  std::unique_ptr<nn::Linear> variance_;
  std::unique_ptr<nn::LayerNorm> output_layer_norm_, variance_layer_norm_;
  nn::ParameterSet parameters_;
};

}  // namespace ctxrl::contextual

#endif  // CTXRL_CONTEXTUAL_CONTEXT_ENCODER_H_
