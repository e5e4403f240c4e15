// File: nn/dropout.h
//
// Inverted dropout, as torch.nn.Dropout: in training every element is zeroed with
// probability p and the survivors are scaled by 1 / (1 − p), so the expectation is unchanged;
// at evaluation it is the identity. Masks come from the caller's Rng stream (fork one per
// consumer), so a run is reproducible.
#ifndef CTXRL_NN_DROPOUT_H_
#define CTXRL_NN_DROPOUT_H_

#include "autodiff/var.h"
#include "base/rng.h"

namespace ctxrl::nn {

// x ⊙ m / (1 − p) with m ~ Bernoulli(1 − p) per element, drawn from `rng` in row-major order.
// Any shape. p = 1 gives zeros. REQUIRES: 0 <= p <= 1.
template <typename T>
autodiff::BasicVar<T> DropoutForward(const autodiff::BasicVar<T>& x, double p, Rng& rng);

class Dropout {
 public:
  // REQUIRES: 0 <= p <= 1.
  explicit Dropout(double p);
  // Training: DropoutForward(x, p, rng). Evaluation: x itself (rng is not advanced).
  autodiff::Var Forward(const autodiff::Var& x, bool training, Rng& rng) const;
  double p() const { return p_; }

 private:
  double p_;
};

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_DROPOUT_H_
