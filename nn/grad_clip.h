// File: nn/grad_clip.h
//
// Global gradient-norm clipping, as torch.nn.utils.clip_grad_norm_: the L2 norm of all
// gradients taken together is computed, and if it exceeds `max_norm` every gradient is scaled
// by max_norm / (norm + 1e-6). AMAGO clips at 1.0.
#ifndef CTXRL_NN_GRAD_CLIP_H_
#define CTXRL_NN_GRAD_CLIP_H_

#include <vector>

#include "autodiff/var.h"
#include "nn/parameter_set.h"

namespace ctxrl::nn {

// The global L2 norm of the parameters' gradients (parameters with no gradient yet count as
// zero), accumulated in double.
double GradientNorm(const std::vector<autodiff::Var>& parameters);

// Scales the gradients in place so that their global norm is at most `max_norm`, and returns
// the norm before clipping. Gradients are left alone when the norm is already within the
// bound, or when it is not finite (the caller should check the returned value and skip the
// step). REQUIRES: max_norm > 0.
double ClipGradientNorm(const std::vector<autodiff::Var>& parameters, double max_norm);
double ClipGradientNorm(const ParameterSet& parameters, double max_norm);

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_GRAD_CLIP_H_
