// File: rl/amago/two_hot.h
//
// AMAGO-2's classification critics (NCriticsTwoHot, after Dreamer-V3): a value is a
// distribution over `num_bins` bins whose centres are evenly spaced in symlog space,
//   b_i = linspace(symlog(min_return), symlog(max_return), num_bins)_i,
//   symlog(x) = sign(x) log(1 + |x|),   symexp(y) = sign(y) (exp|y| - 1),
// read as value = symexp(sum_i p_i b_i) (the mean is taken in symlog space), and trained by
// cross-entropy against a two-hot label of the target: the two bins around symlog(y) share
// the mass in proportion to closeness (all of it on the edge bin outside the support).
//
// The probabilities are AMAGO's "safe" ones: p = c / S, c = clip(softmax(z), 1e-6, 0.999),
// S = sum_i c_i. (AMAGO divides by a detached sum, but torch's Categorical then normalises again
// with a live one, so the gradient is that of c / S, which is what is computed here.)
//
// The two graph functions are fused ops, one pass per row of bins (a critic evaluates millions
// of bins per update; as compositions of softmax, clamp, sums and logs they made a dozen
// memory-bound passes), with their own backward rules, checked against central differences in
// double (two_hot_test.cc). With s = softmax(z) and in_i = 1[1e-6 <= s_i <= 0.999] (the clamp's
// gradient mask), both back-propagate through dz_j = s_j (g_j - sum_i g_i s_i) with
//   cross-entropy  L = -sum_i y_i log(c_i / S):   g_i = in_i (Y / S - y_i / c_i),  Y = sum_i y_i
//   expectation    E = sum_i b_i c_i / S:         g_i = in_i dE (b_i - E) / S.
#ifndef CTXRL_RL_AMAGO_TWO_HOT_H_
#define CTXRL_RL_AMAGO_TWO_HOT_H_

#include <cstdint>
#include <vector>

#include "autodiff/var.h"

namespace ctxrl::rl::amago {

double Symlog(double x);
double Symexp(double y);

class TwoHotBins {
 public:
  // REQUIRES: num_bins >= 2, min_return < max_return.
  TwoHotBins(int num_bins, double min_return, double max_return);

  int num_bins() const { return static_cast<int>(centres_.size()); }
  // The bin centres in symlog space, [num_bins], increasing.
  const std::vector<double>& centres() const { return centres_; }

  // The two-hot label of `value` (raw units) into label[0, num_bins): weights w_below, w_above
  // on the bins around symlog(value), w_below = |b_above - y| / (|b_above - y| + |y - b_below|);
  // one-hot on the edge bin when symlog(value) lies outside the support.
  void Encode(double value, float* label) const;
  // symexp(sum_i probs_i b_i) for probs[0, num_bins) (a distribution).
  double Decode(const float* probs) const;

 private:
  std::vector<double> centres_;
};

// The classification loss of each row of bins (the last axis), -sum_i y_i log p_i with p as
// above: logits [..., bins]; labels [..., bins] whose rows repeat over the logits' leading
// axes (their row count divides the logits': one label for every ensemble member, say) ->
// [..., 1]. Minimised over the logits at p = label. Gradients reach the logits only.
template <typename T>
autodiff::BasicVar<T> TwoHotCrossEntropy(const autodiff::BasicVar<T>& logits,
                                         const autodiff::BasicVar<T>& labels);

// sum_i p_i b_i (symlog space) of each row: logits [..., bins], centres [bins] (a constant)
// -> [..., 1]. Gradients reach the logits.
template <typename T>
autodiff::BasicVar<T> TwoHotExpectation(const autodiff::BasicVar<T>& logits,
                                        const autodiff::BasicVar<T>& centres);

// symexp(y) elementwise as exp(relu(y)) - exp(relu(-y)) (equal to sign(y)(exp|y| - 1) for every
// y, and differentiable away from 0). Any shape.
template <typename T>
autodiff::BasicVar<T> SymexpVar(const autodiff::BasicVar<T>& y);

}  // namespace ctxrl::rl::amago

#endif  // CTXRL_RL_AMAGO_TWO_HOT_H_
