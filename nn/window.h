// File: nn/window.h
//
// The context encoder's input pipeline over a window of K transition tokens
// x [batch, K, features], each token = concat(s, a, Δs) (docs/methods.md):
//   training:   ShuffleTokens → RandomInputMask → embedding → RandomTokenSubset(k)
//   evaluation: (no shuffle, no mask)  embedding → EvenlySpacedTokens(k)
// with k = SubsetSize(K, 0.2) (K = 24 → 4, K = 128 → 25). The order of the steps is the
// caller's; these are the pieces. All randomness comes from the caller's Rng stream.
#ifndef CTXRL_NN_WINDOW_H_
#define CTXRL_NN_WINDOW_H_

#include <cstdint>
#include <vector>

#include "autodiff/var.h"
#include "base/rng.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {

// A 0/1 mask [batch, tokens, sum(segments)]: for every (sample, token, segment) one
// Bernoulli(p) draw (in that row-major order) decides whether the whole segment (e.g. the s,
// the a or the Δs of that token) is zeroed. REQUIRES: 0 <= p <= 1, segments positive.
template <typename T>
tensor::BasicTensor<T> InputMaskTensor(int64_t batch, int64_t tokens,
                                       const std::vector<int64_t>& segments, double p, Rng& rng);

// Random input masking (paper §4.1): zeroes the s, a and Δs of every token independently with
// probability p, on the raw inputs, without rescaling (unlike dropout). The rate is a config
// value: docs/decisions.md defaults to 0.15; the reference code's presets are 0.2 (DMA*) and
// 0.4 (DMA*-SH).
class RandomInputMask {
 public:
  // segments: the widths of the token's parts, e.g. {obs_dim, act_dim, obs_dim}.
  // REQUIRES: 0 <= p <= 1, segments non-empty and positive.
  RandomInputMask(std::vector<int64_t> segments, double p);

  // x: [batch, tokens, sum(segments)] -> same shape. Training multiplies by
  // InputMaskTensor(...); evaluation (or p = 0) returns x and leaves rng alone.
  template <typename T>
  autodiff::BasicVar<T> Forward(const autodiff::BasicVar<T>& x, bool training, Rng& rng) const;

  double p() const { return p_; }
  const std::vector<int64_t>& segments() const { return segments_; }

 private:
  std::vector<int64_t> segments_;
  int64_t features_;
  double p_;
};

// The number of tokens the encoder sees: int(fraction · tokens) as Python's int() truncates,
// at least 1. REQUIRES: tokens > 0, 0 < fraction <= 1.
int64_t SubsetSize(int64_t tokens, double fraction);

// numpy's linspace(0, tokens − 1, k) cast to int: K = 24, k = 4 → {0, 7, 15, 23}.
// REQUIRES: 1 <= k <= tokens.
std::vector<int64_t> EvenlySpacedIndices(int64_t tokens, int64_t k);

// The tokens in one random order shared by the whole batch (Rng::Permutation).
// x: [batch, tokens, features] -> same shape.
template <typename T>
autodiff::BasicVar<T> ShuffleTokens(const autodiff::BasicVar<T>& x, Rng& rng);

// For each sample independently, k distinct tokens in random order (the first k of a fresh
// permutation per sample). x: [batch, tokens, features] -> [batch, k, features].
// REQUIRES: 1 <= k <= tokens.
template <typename T>
autodiff::BasicVar<T> RandomTokenSubset(const autodiff::BasicVar<T>& x, int64_t k, Rng& rng);

// The tokens at EvenlySpacedIndices(tokens, k), for every sample (evaluation).
// x: [batch, tokens, features] -> [batch, k, features].
template <typename T>
autodiff::BasicVar<T> EvenlySpacedTokens(const autodiff::BasicVar<T>& x, int64_t k);

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_WINDOW_H_
