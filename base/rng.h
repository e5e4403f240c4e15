// File: base/rng.h
//
// A seeded, counter-based random number generator whose output is fixed by this file alone:
// the same (seed, stream) gives the same numbers on every machine, compiler and library
// version. We never use std::*_distribution or absl::BitGen, whose outputs may change.
//
// The generator keeps a 64-bit key, derived from (seed, stream), and a counter; draw i is
// SplitMix64's finaliser applied to key + i * golden_ratio. Streams with different keys are
// independent for all practical purposes, so every consumer (an environment instance, a
// replay sampler, a dropout mask) forks its own stream instead of sharing one generator.
//
//   Rng rng(/*seed=*/7);
//   Rng env_rng = rng.Fork(/*stream=*/context_index);
//   double u = env_rng.UniformDouble();
#ifndef CTXRL_BASE_RNG_H_
#define CTXRL_BASE_RNG_H_

#include <cstdint>
#include <vector>

#include "absl/types/span.h"

namespace ctxrl {

class Rng {
 public:
  // A generator for `stream` of `seed`. Different (seed, stream) pairs give independent
  // sequences.
  explicit Rng(uint64_t seed, uint64_t stream = 0);

  // An independent generator derived from this one's key and `stream`; does not advance
  // this generator. Fork(a).Fork(b) and Fork(b).Fork(a) differ.
  Rng Fork(uint64_t stream) const;

  // Raw 64 uniformly random bits.
  uint64_t NextU64();

  // Uniform in [0, 1) with 53 random bits.
  double UniformDouble();
  // Uniform in [0, 1) with 24 random bits (every float in the grid is reachable).
  float UniformFloat();
  // Uniform in [lo, hi). REQUIRES: lo <= hi.
  double Uniform(double lo, double hi);

  // Standard normal N(0, 1) by the Box-Muller transform (two raw draws per call).
  double Normal();

  // Uniform integer in [0, n) without modulo bias (Lemire's method). REQUIRES: n > 0.
  uint64_t UniformInt(uint64_t n);

  // True with probability p (p is clamped to [0, 1]).
  bool Bernoulli(double p);

  // A uniformly random permutation of 0..n-1 (Fisher-Yates).
  std::vector<int> Permutation(int n);
  // Shuffles `values` in place (Fisher-Yates).
  void Shuffle(absl::Span<int> values);

  // Fills `out` with U[lo, hi) floats / N(mean, stddev^2) floats / {0, 1} Bernoulli(p) floats.
  void FillUniform(absl::Span<float> out, float lo, float hi);
  void FillNormal(absl::Span<float> out, float mean, float stddev);
  void FillBernoulli(absl::Span<float> out, double p);

  // The generator's whole state: a generator rebuilt by FromState(key(), counter()) continues
  // exactly where this one is (checkpoints save streams this way).
  uint64_t key() const { return key_; }
  uint64_t counter() const { return counter_; }
  static Rng FromState(uint64_t key, uint64_t counter) { return Rng(key, counter, true); }

 private:
  Rng(uint64_t key, uint64_t counter, bool /*raw*/) : key_(key), counter_(counter) {}

  uint64_t key_;
  uint64_t counter_ = 0;
};

// SplitMix64's finaliser: a bijective 64-bit mix with full avalanche. Useful to derive seeds.
uint64_t MixBits(uint64_t x);

}  // namespace ctxrl

#endif  // CTXRL_BASE_RNG_H_
