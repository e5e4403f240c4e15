// File: autodiff/ops/ops.h
//
// Every autodiff op, for code that uses many of them.
#ifndef CTXRL_AUTODIFF_OPS_OPS_H_
#define CTXRL_AUTODIFF_OPS_OPS_H_

#include "autodiff/ops/activation.h"
#include "autodiff/ops/arithmetic.h"
#include "autodiff/ops/loss.h"
#include "autodiff/ops/math.h"
#include "autodiff/ops/matmul.h"
#include "autodiff/ops/reduce.h"
#include "autodiff/ops/shape.h"
#include "autodiff/ops/softmax.h"
#include "autodiff/var.h"

#endif  // CTXRL_AUTODIFF_OPS_OPS_H_
