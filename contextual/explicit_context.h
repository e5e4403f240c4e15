// File: contextual/explicit_context.h
//
// The explicit context as context-aware methods (Concat, DA) see it: each row of a batch's
// true contexts [B, C] (rl/replay_buffer.h: Table 1's parameters, raw physical values), scaled
// per parameter as MethodConfig.context_scaling says (docs/methods.md, "explicit context").
#ifndef CTXRL_CONTEXTUAL_EXPLICIT_CONTEXT_H_
#define CTXRL_CONTEXTUAL_EXPLICIT_CONTEXT_H_

#include <cstdint>
#include <vector>

#include "contextual/method_config.pb.h"
#include "envs/context_sets.h"
#include "tensor/tensor.h"

namespace ctxrl::contextual {

class ExplicitContext {
 public:
  // `ranges`: the env's parameters in column order. REQUIRES: non-empty; a scaling other
  // than UNSPECIFIED.
  ExplicitContext(std::vector<envs::ContextRange> ranges, ContextScaling scaling);

  int64_t dim() const { return static_cast<int64_t>(ranges_.size()); }
  // contexts [B, dim] -> [B, dim], scaled. REQUIRES: that shape (CHECK names it).
  tensor::Tensor Scale(const tensor::Tensor& contexts) const;

  // The training range a parameter is scaled by: [train_min, train_max], or the smallest
  // and largest listed value for a listed parameter.
  static void TrainingRange(const envs::ContextRange& range, double* lo, double* hi);

 private:
  std::vector<envs::ContextRange> ranges_;
  ContextScaling scaling_;
  std::vector<float> scale_, offset_;  // [dim]: c' = c * scale + offset
};

// The rows of `rows` [B, C] that consecutive blocks share: [g, C] holding the first row of
// each of g consecutive blocks of B / g identical rows (a stratified replay batch: 20 blocks
// of 12 rows, one per training context), or all B rows when they do not fall into such
// blocks. Adapter weights generated for the g block rows apply to all B (nn/adapter.h).
tensor::Tensor SharedRowBlocks(const tensor::Tensor& rows);

}  // namespace ctxrl::contextual

#endif  // CTXRL_CONTEXTUAL_EXPLICIT_CONTEXT_H_
