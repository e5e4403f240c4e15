// File: nn/init.h
//
// Parameter initialisation. PyTorch's default for nn.Linear (and hypnettorch's) is
// U(-1/sqrt(fan_in), 1/sqrt(fan_in)) for weights and biases alike; we use the same so that
// results are comparable with the reference implementation.
#ifndef CTXRL_NN_INIT_H_
#define CTXRL_NN_INIT_H_

#include <cstdint>

#include "base/rng.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {

// A tensor of `shape` with U(-1/sqrt(fan_in), 1/sqrt(fan_in)) entries. REQUIRES: fan_in > 0.
tensor::Tensor UniformFanIn(const tensor::Shape& shape, int64_t fan_in, Rng& rng);

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_INIT_H_
