// File: tensor/random.h
//
// Random fills from base/'s reproducible generator (never std distributions).
#ifndef CTXRL_TENSOR_RANDOM_H_
#define CTXRL_TENSOR_RANDOM_H_

#include "base/rng.h"
#include "tensor/tensor.h"

namespace ctxrl::tensor {

// U[lo, hi) in every element.
template <typename T>
void FillUniform(const BasicTensor<T>& x, Rng& rng, double lo, double hi);
// N(mean, stddev^2) in every element.
template <typename T>
void FillNormal(const BasicTensor<T>& x, Rng& rng, double mean, double stddev);
// 1 with probability p, else 0, in every element.
template <typename T>
void FillBernoulli(const BasicTensor<T>& x, Rng& rng, double p);

// Allocating forms.
template <typename T>
BasicTensor<T> RandomUniform(const Shape& shape, Rng& rng, double lo = 0.0, double hi = 1.0);
template <typename T>
BasicTensor<T> RandomNormal(const Shape& shape, Rng& rng, double mean = 0.0, double stddev = 1.0);

}  // namespace ctxrl::tensor

#endif  // CTXRL_TENSOR_RANDOM_H_
