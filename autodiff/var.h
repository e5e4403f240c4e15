// File: autodiff/var.h
//
// Reverse-mode automatic differentiation, eager (define-by-run). A `BasicVar<T>` is a node of
// the computation graph: a value, and, if it requires a gradient, the op that made it and a
// backward rule. Ops on Vars (autodiff/ops/) evaluate at once and record the graph only when
// some input requires a gradient and no `NoGradScope` is active, so inference builds nothing.
//
//   Var w = Var::Parameter(tensor::RandomNormal<float>({4, 3}, rng));
//   Var loss = Mean(Square(MatMul(x, w) - y));
//   loss.Backward();          // w.grad() now holds d loss / d w (accumulated)
//
// Var copies are shallow: they share the node. `Var` computes in float32; `DVar` (double)
// runs the same ops so that every gradient can be checked by finite differences.
#ifndef CTXRL_AUTODIFF_VAR_H_
#define CTXRL_AUTODIFF_VAR_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tensor/tensor.h"

namespace ctxrl::autodiff {

struct OpDef;
template <typename T>
class OpInputs;
template <typename T>
class GradSink;

template <typename T>
using ForwardFn =
    std::function<void(const OpInputs<T>& inputs, const tensor::BasicTensor<T>& output)>;
template <typename T>
using BackwardFn =
    std::function<void(const OpInputs<T>& inputs, const tensor::BasicTensor<T>& output,
                       const tensor::BasicTensor<T>& grad_output, GradSink<T>& sink)>;

// One node of the graph. Users hold it through BasicVar; ops and the engine read it.
template <typename T>
struct Node {
  Node() = default;
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;
  // Releases the input chain iteratively: dropping a deep graph must not recurse.
  ~Node();

  const OpDef* op = nullptr;  // null for leaves (parameters and constants)
  tensor::BasicTensor<T> value;
  tensor::BasicTensor<T> grad;  // undefined until a backward pass reaches this node
  // The gradient is logically zero but its buffer still holds an earlier pass's values (a
  // compiled replay's reused buffers): the first writer overwrites or zero-fills it.
  bool grad_stale = false;
  bool requires_grad = false;
  std::vector<std::shared_ptr<Node>> inputs;  // empty for leaves and once the graph is freed
  BackwardFn<T> backward;
  // Kept only while tracing (TracingScope), so that a compiled graph can replay the op.
  ForwardFn<T> forward;
  bool is_view = false;  // the value aliases input 0's buffer (Reshape)
  std::string name;  // parameters' names, for messages
};

template <typename T>
class BasicVar {
 public:
  // An undefined Var (no node).
  BasicVar() = default;

  // A leaf that never receives a gradient.
  static BasicVar Constant(tensor::BasicTensor<T> value);
  // A leaf whose gradient is accumulated by Backward() (a trainable parameter).
  static BasicVar Parameter(tensor::BasicTensor<T> value, std::string name = "");

  bool defined() const { return node_ != nullptr; }
  const tensor::BasicTensor<T>& value() const;
  // The accumulated gradient; undefined (defined() false) until a backward pass reached it.
  const tensor::BasicTensor<T>& grad() const;
  bool requires_grad() const;
  const tensor::Shape& shape() const { return value().shape(); }
  int rank() const { return value().rank(); }
  int64_t dim(int axis) const { return value().dim(axis); }
  std::string ShapeString() const { return value().ShapeString(); }
  // The op that produced this Var ("leaf" for leaves).
  std::string op_name() const;
  const std::string& name() const;

  // Back-propagates d this / d every Var it depends on, accumulating into the gradients of
  // leaves that require one. REQUIRES: a scalar (one element) Var — for any other shape pass
  // a seed gradient; CHECK-fails naming the shape otherwise. The graph (intermediate values
  // kept for backward, and the links) is freed afterwards unless `retain_graph`.
  void Backward(bool retain_graph = false) const;
  // As above with d loss / d this = `seed`. REQUIRES: seed has this Var's shape.
  void Backward(const tensor::BasicTensor<T>& seed, bool retain_graph = false) const;

  // Drops the accumulated gradient of this leaf.
  void ZeroGrad() const;

  Node<T>* node() const { return node_.get(); }
  const std::shared_ptr<Node<T>>& shared_node() const { return node_; }
  explicit BasicVar(std::shared_ptr<Node<T>> node) : node_(std::move(node)) {}

 private:
  std::shared_ptr<Node<T>> node_;
};

using Var = BasicVar<float>;
using DVar = BasicVar<double>;

// One Constant per tensor, in order (a loss's inputs, a method's conditioning).
std::vector<Var> Constants(const std::vector<tensor::Tensor>& tensors);

// The same value with no gradient path (stop-gradient).
template <typename T>
BasicVar<T> Detach(const BasicVar<T>& x);

// While alive on this thread, ops record no graph (inference, target networks, Polyak).
class NoGradScope {
 public:
  NoGradScope();
  ~NoGradScope();
  NoGradScope(const NoGradScope&) = delete;
  NoGradScope& operator=(const NoGradScope&) = delete;

 private:
  bool previous_;
};

// False inside a NoGradScope.
bool GradEnabled();

// While alive on this thread, ops keep their forward rule and their inputs even where no
// gradient is needed (NoGradScope included), so that the whole computation can be replayed by
// a CompiledGraph (autodiff/compiled_graph.h).
class TracingScope {
 public:
  TracingScope();
  ~TracingScope();
  TracingScope(const TracingScope&) = delete;
  TracingScope& operator=(const TracingScope&) = delete;

 private:
  bool previous_;
};

bool Tracing();

extern template class BasicVar<float>;
extern template class BasicVar<double>;

}  // namespace ctxrl::autodiff

#endif  // CTXRL_AUTODIFF_VAR_H_
