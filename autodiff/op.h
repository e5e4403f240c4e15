// File: autodiff/op.h
//
// How an op is defined. Every op is a free function that evaluates its output now and, only
// if an input requires a gradient, records a backward rule:
//
//   CTXRL_AUTODIFF_OP(kTanh, "tanh");
//   template <typename T> BasicVar<T> Tanh(const BasicVar<T>& x) {
//     return MakeOp<T>(kTanh, x.shape(), {x},
//         [](const OpInputs<T>& in, const Tensor& y) { y.array() = in.value(0).array().tanh(); },
//         [](const OpInputs<T>& in, const Tensor& y, const Tensor& gy, GradSink<T>& sink) {
//           if (sink.needs(0)) sink.grad(0).array() += gy.array() * (1 - y.array().square());
//         });
//   }
//
// Forward and backward read their operands only through `OpInputs`/`GradSink` and write into
// buffers they are given (never capturing input tensors), so the same definitions can later be
// replayed by a traced, preplanned graph. Backward rules always *accumulate*.
#ifndef CTXRL_AUTODIFF_OP_H_
#define CTXRL_AUTODIFF_OP_H_

#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "absl/types/span.h"
#include "autodiff/var.h"
#include "tensor/broadcast.h"
#include "tensor/tensor.h"

namespace ctxrl::autodiff {

// The identity of an op kind. Constructing one registers its name (see RegisteredOps), which
// lets the gradient-check coverage test find ops that have no check.
struct OpDef {
  // `registered` = false keeps a test-only op out of RegisteredOps(). `elementwise`: output
  // element i depends only on element i of the inputs (after broadcasting), and the forward
  // rule reads nothing but its OpInputs, so a compiled graph may run it on row blocks of its
  // operands (fusion; autodiff/compiled_graph.h).
  explicit OpDef(const char* op_name, bool registered = true, bool elementwise = false);
  const char* name;
  bool elementwise;
};

// Sorted names of every op linked into this binary.
std::vector<std::string> RegisteredOps();

#define CTXRL_AUTODIFF_OP(symbol, op_name) static const ::ctxrl::autodiff::OpDef symbol(op_name)
#define CTXRL_AUTODIFF_ELEMENTWISE_OP(symbol, op_name) \
  static const ::ctxrl::autodiff::OpDef symbol(op_name, true, /*elementwise=*/true)

// Read access to an op's input values.
template <typename T>
class OpInputs {
 public:
  explicit OpInputs(absl::Span<const std::shared_ptr<Node<T>>> nodes) : nodes_(nodes) {}
  const tensor::BasicTensor<T>& value(int i) const { return nodes_[static_cast<size_t>(i)]->value; }
  int size() const { return static_cast<int>(nodes_.size()); }

 private:
  absl::Span<const std::shared_ptr<Node<T>>> nodes_;
};

// Where a backward rule accumulates its input gradients.
template <typename T>
class GradSink {
 public:
  explicit GradSink(absl::Span<const std::shared_ptr<Node<T>>> nodes) : nodes_(nodes) {}
  // Whether input i needs a gradient; rules skip the work for inputs that don't.
  bool needs(int i) const { return nodes_[static_cast<size_t>(i)]->requires_grad; }
  // Input i's gradient buffer (zeros the first time), shaped like input i. Add into it.
  // REQUIRES: needs(i).
  const tensor::BasicTensor<T>& grad(int i) const;

  // For a rule that writes *every* element of input i's gradient in one pass or product:
  // the buffer and the factor to apply to its current contents, 0 while they are still
  // logically zero (the first writer of a pass: no zero fill, a store instead of an add) and 1
  // otherwise. REQUIRES: needs(i); the rule writes grad = beta·grad + contribution everywhere.
  struct Target {
    const tensor::BasicTensor<T>& grad;
    T beta;
  };
  Target full_write(int i) const;

 private:
  absl::Span<const std::shared_ptr<Node<T>>> nodes_;
};

// Allocates the output (`shape`), runs `forward` into it, and records `backward` when some
// input requires a gradient and gradients are enabled.
template <typename T>
BasicVar<T> MakeOp(const OpDef& op, const tensor::Shape& shape,
                   std::initializer_list<BasicVar<T>> inputs, const ForwardFn<T>& forward,
                   BackwardFn<T> backward);
template <typename T>
BasicVar<T> MakeOp(const OpDef& op, const tensor::Shape& shape, std::vector<BasicVar<T>> inputs,
                   const ForwardFn<T>& forward, BackwardFn<T> backward);
// For ops whose output aliases an input's buffer (Reshape): `value` is that view.
template <typename T>
BasicVar<T> MakeViewOp(const OpDef& op, tensor::BasicTensor<T> value, const BasicVar<T>& input,
                       BackwardFn<T> backward);

// grad (+)= the sum over broadcast dimensions of f(x, y), where f(x, y) broadcasts to
// `full_shape`: the one place where backward rules un-broadcast (AccumulateSum below is its
// allocation-free special case f(x, y) = scale·x).
template <typename T, typename F>
void AccumulateUnbroadcast(const tensor::BasicTensor<T>& grad, const tensor::BasicTensor<T>& x,
                           const tensor::BasicTensor<T>& y, const tensor::Shape& full_shape, F f) {
  if (grad.shape() == full_shape) {
    tensor::BroadcastBinary(x, y, grad, /*accumulate=*/true, f);
    return;
  }
  tensor::BasicTensor<T> full = tensor::BasicTensor<T>::Empty(full_shape);
  tensor::BroadcastBinary(x, y, full, /*accumulate=*/false, f);
  tensor::SumToShape(full, grad, /*accumulate=*/true);
}

// grad (+)= scale · (g summed over the dimensions in which grad is broadcast).
template <typename T>
void AccumulateSum(const tensor::BasicTensor<T>& grad, const tensor::BasicTensor<T>& g, T scale) {
  if (grad.shape() == g.shape()) {
    grad.array() += scale * g.array();
  } else {
    tensor::SumToShape(g, grad, /*accumulate=*/true, scale);
  }
}

// The same into input i of `sink`, storing rather than adding when its gradient is fresh.
template <typename T>
void AccumulateSum(GradSink<T>& sink, int i, const tensor::BasicTensor<T>& g, T scale) {
  const typename GradSink<T>::Target target = sink.full_write(i);
  if (target.beta != T(0)) {
    AccumulateSum(target.grad, g, scale);
  } else if (target.grad.shape() == g.shape()) {
    target.grad.array() = scale * g.array();
  } else {
    tensor::SumToShape(g, target.grad, /*accumulate=*/false, scale);
  }
}

}  // namespace ctxrl::autodiff

#endif  // CTXRL_AUTODIFF_OP_H_
