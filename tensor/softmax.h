// File: tensor/softmax.h
//
// Numerically stable softmax, log-softmax and log-sum-exp along one axis.
#ifndef CTXRL_TENSOR_SOFTMAX_H_
#define CTXRL_TENSOR_SOFTMAX_H_

#include "tensor/tensor.h"

namespace ctxrl::tensor {

// exp(x - max) / sum(exp(x - max)) along `axis`; same shape as x.
template <typename T>
BasicTensor<T> Softmax(const BasicTensor<T>& x, int axis);
// x - LogSumExp(x, axis, keep_dims=true); same shape as x.
template <typename T>
BasicTensor<T> LogSoftmax(const BasicTensor<T>& x, int axis);
// log(sum(exp(x))) along `axis`, computed as max + log(sum(exp(x - max))).
template <typename T>
BasicTensor<T> LogSumExp(const BasicTensor<T>& x, int axis, bool keep_dims);

}  // namespace ctxrl::tensor

#endif  // CTXRL_TENSOR_SOFTMAX_H_
