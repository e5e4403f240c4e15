#include "autodiff/op.h"

#include <algorithm>
#include <mutex>
#include <set>

#include "base/check.h"

namespace ctxrl::autodiff {
namespace {

struct OpRegistry {
  std::mutex mutex;
  std::set<std::string> names;
};

OpRegistry& GetOpRegistry() {
  static OpRegistry* registry = new OpRegistry();
  return *registry;
}

template <typename T>
BasicVar<T> Record(const OpDef& op, tensor::BasicTensor<T> value, std::vector<BasicVar<T>> inputs,
                   const ForwardFn<T>* forward, BackwardFn<T> backward) {
  auto node = std::make_shared<Node<T>>();
  node->op = &op;
  node->value = std::move(value);
  bool any = false;
  for (const BasicVar<T>& input : inputs) {
    CTXRL_CHECK(input.defined()) << "op " << op.name << " got an undefined input";
    any |= input.requires_grad();
  }
  node->requires_grad = any && GradEnabled();
  // a traced graph keeps every link, gradient or not, to replay the forward pass
  if (node->requires_grad || Tracing()) {
    node->inputs.reserve(inputs.size());
    for (BasicVar<T>& input : inputs) node->inputs.push_back(input.shared_node());
  }
  if (node->requires_grad) node->backward = std::move(backward);
  if (Tracing()) {
    if (forward != nullptr) {
      node->forward = *forward;
    } else {
      node->is_view = true;
    }
  }
  return BasicVar<T>(std::move(node));
}

}  // namespace

OpDef::OpDef(const char* op_name, bool registered, bool is_elementwise)
    : name(op_name), elementwise(is_elementwise) {
  if (!registered) return;
  OpRegistry& registry = GetOpRegistry();
  std::lock_guard<std::mutex> lock(registry.mutex);
  registry.names.insert(op_name);
}

std::vector<std::string> RegisteredOps() {
  OpRegistry& registry = GetOpRegistry();
  std::lock_guard<std::mutex> lock(registry.mutex);
  return std::vector<std::string>(registry.names.begin(), registry.names.end());
}

template <typename T>
const tensor::BasicTensor<T>& GradSink<T>::grad(int i) const {
  Node<T>& node = *nodes_[static_cast<size_t>(i)];
  CTXRL_CHECK(node.requires_grad) << "GradSink::grad(" << i << ") of an input needing none";
  if (!node.grad.defined()) {
    node.grad = tensor::BasicTensor<T>::Zeros(node.value.shape());
  } else if (node.grad_stale) {
    node.grad.SetZero();
  }
  node.grad_stale = false;
  return node.grad;
}

template <typename T>
typename GradSink<T>::Target GradSink<T>::full_write(int i) const {
  Node<T>& node = *nodes_[static_cast<size_t>(i)];
  CTXRL_CHECK(node.requires_grad) << "GradSink::full_write(" << i << ") of an input needing none";
  T beta = T(1);
  if (!node.grad.defined()) {
    node.grad = tensor::BasicTensor<T>::Empty(node.value.shape());
    beta = T(0);
  } else if (node.grad_stale) {
    beta = T(0);
  }
  node.grad_stale = false;
  return {node.grad, beta};
}

template <typename T>
BasicVar<T> MakeOp(const OpDef& op, const tensor::Shape& shape, std::vector<BasicVar<T>> inputs,
                   const ForwardFn<T>& forward, BackwardFn<T> backward) {
  tensor::BasicTensor<T> value = tensor::BasicTensor<T>::Empty(shape);
  {
    std::vector<std::shared_ptr<Node<T>>> nodes;
    nodes.reserve(inputs.size());
    for (const BasicVar<T>& input : inputs) {
      CTXRL_CHECK(input.defined()) << "op " << op.name << " got an undefined input";
      nodes.push_back(input.shared_node());
    }
    forward(OpInputs<T>(absl::MakeConstSpan(nodes)), value);
  }
  return Record(op, std::move(value), std::move(inputs), &forward, std::move(backward));
}

template <typename T>
BasicVar<T> MakeOp(const OpDef& op, const tensor::Shape& shape,
                   std::initializer_list<BasicVar<T>> inputs, const ForwardFn<T>& forward,
                   BackwardFn<T> backward) {
  return MakeOp<T>(op, shape, std::vector<BasicVar<T>>(inputs), forward, std::move(backward));
}

template <typename T>
BasicVar<T> MakeViewOp(const OpDef& op, tensor::BasicTensor<T> value, const BasicVar<T>& input,
                       BackwardFn<T> backward) {
  return Record<T>(op, std::move(value), {input}, nullptr, std::move(backward));
}

#define CTXRL_INSTANTIATE(T)                                                                 \
  template class GradSink<T>;                                                                \
  template BasicVar<T> MakeOp<T>(const OpDef&, const tensor::Shape&, std::vector<BasicVar<T>>, \
                                 const ForwardFn<T>&, BackwardFn<T>);                        \
  template BasicVar<T> MakeOp<T>(const OpDef&, const tensor::Shape&,                         \
                                 std::initializer_list<BasicVar<T>>, const ForwardFn<T>&,    \
                                 BackwardFn<T>);                                             \
  template BasicVar<T> MakeViewOp<T>(const OpDef&, tensor::BasicTensor<T>, const BasicVar<T>&, \
                                     BackwardFn<T>);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::autodiff
