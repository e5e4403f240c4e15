#include "autodiff/var.h"

#include <unordered_set>
#include <utility>

#include "autodiff/op.h"
#include "base/check.h"

namespace ctxrl::autodiff {
namespace {

thread_local bool grad_enabled = true;
thread_local bool tracing = false;

// Nodes that need a backward pass, inputs before users, found with an explicit stack
// (LSTM unrolls are deeper than the call stack allows for recursion).
// Owning pointers: freeing the graph while walking it must not destroy nodes still to visit.
template <typename T>
std::vector<std::shared_ptr<Node<T>>> TopologicalOrder(const std::shared_ptr<Node<T>>& root) {
  std::vector<std::shared_ptr<Node<T>>> order;
  std::unordered_set<Node<T>*> visited;
  std::vector<std::pair<Node<T>*, size_t>> stack;  // node, next input to visit
  std::vector<const std::shared_ptr<Node<T>>*> owners = {&root};
  stack.emplace_back(root.get(), 0);
  visited.insert(root.get());
  while (!stack.empty()) {
    auto& [node, next] = stack.back();
    if (next < node->inputs.size()) {
      const std::shared_ptr<Node<T>>& input = node->inputs[next++];
      if (input->requires_grad && visited.insert(input.get()).second) {
        owners.push_back(&input);
        stack.emplace_back(input.get(), 0);
      }
      continue;
    }
    order.push_back(*owners[stack.size() - 1]);
    owners.pop_back();
    stack.pop_back();
  }
  return order;
}

}  // namespace

template <typename T>
Node<T>::~Node() {
  std::vector<std::shared_ptr<Node>> pending = std::move(inputs);
  while (!pending.empty()) {
    std::shared_ptr<Node> node = std::move(pending.back());
    pending.pop_back();
    // the last owner takes the node's inputs over before the node dies
    if (node.use_count() == 1) {
      for (auto& input : node->inputs) pending.push_back(std::move(input));
      node->inputs.clear();
    }
  }
}

template <typename T>
BasicVar<T> BasicVar<T>::Constant(tensor::BasicTensor<T> value) {
  CTXRL_CHECK(value.defined()) << "Var::Constant of an undefined tensor";
  auto node = std::make_shared<Node<T>>();
  node->value = std::move(value);
  return BasicVar(std::move(node));
}

template <typename T>
BasicVar<T> BasicVar<T>::Parameter(tensor::BasicTensor<T> value, std::string name) {
  CTXRL_CHECK(value.defined()) << "Var::Parameter of an undefined tensor";
  auto node = std::make_shared<Node<T>>();
  node->value = std::move(value);
  node->requires_grad = true;
  node->name = std::move(name);
  return BasicVar(std::move(node));
}

template <typename T>
const tensor::BasicTensor<T>& BasicVar<T>::value() const {
  CTXRL_CHECK(node_ != nullptr) << "value() of an undefined Var";
  return node_->value;
}

template <typename T>
const tensor::BasicTensor<T>& BasicVar<T>::grad() const {
  CTXRL_CHECK(node_ != nullptr) << "grad() of an undefined Var";
  return node_->grad;
}

template <typename T>
bool BasicVar<T>::requires_grad() const {
  return node_ != nullptr && node_->requires_grad;
}

template <typename T>
std::string BasicVar<T>::op_name() const {
  CTXRL_CHECK(node_ != nullptr) << "op_name() of an undefined Var";
  return node_->op == nullptr ? "leaf" : node_->op->name;
}

template <typename T>
const std::string& BasicVar<T>::name() const {
  CTXRL_CHECK(node_ != nullptr) << "name() of an undefined Var";
  return node_->name;
}

template <typename T>
void BasicVar<T>::Backward(bool retain_graph) const {
  CTXRL_CHECK(node_ != nullptr) << "Backward() of an undefined Var";
  CTXRL_CHECK_EQ(node_->value.size(), 1)
      << "Backward() without a seed gradient needs a scalar, but the Var has shape "
      << node_->value.ShapeString() << "; pass Backward(seed) with a seed of that shape";
  Backward(tensor::BasicTensor<T>::Full(node_->value.shape(), T(1)), retain_graph);
}

template <typename T>
void BasicVar<T>::Backward(const tensor::BasicTensor<T>& seed, bool retain_graph) const {
  CTXRL_CHECK(node_ != nullptr) << "Backward() of an undefined Var";
  CTXRL_CHECK(seed.shape() == node_->value.shape())
      << "Backward seed " << seed.ShapeString() << " for a Var of shape "
      << node_->value.ShapeString();
  if (!node_->requires_grad) return;  // nothing depends on a parameter
  CTXRL_CHECK(node_->op == nullptr || node_->backward)
      << "Backward() through a graph that an earlier Backward() already freed (op "
      << node_->op->name << "); pass retain_graph=true to the first call";
  const std::vector<std::shared_ptr<Node<T>>> order = TopologicalOrder(node_);
  if (!node_->grad.defined()) node_->grad = tensor::BasicTensor<T>::Zeros(node_->value.shape());
  node_->grad.array() += seed.array();
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    Node<T>* node = it->get();
    if (node->op == nullptr || !node->grad.defined()) continue;  // a leaf, or no path to it
    CTXRL_CHECK(node->backward) << "op " << node->op->name << " has no backward rule recorded";
    const auto inputs = absl::MakeConstSpan(node->inputs);
    GradSink<T> sink(inputs);
    node->backward(OpInputs<T>(inputs), node->value, node->grad, sink);
    if (!retain_graph) {
      // free what only this backward pass needed; keep leaves' gradients
      node->grad = tensor::BasicTensor<T>();
      node->inputs.clear();
      node->backward = nullptr;
    }
  }
  if (retain_graph) {
    for (const auto& node : order) {
      if (node->op != nullptr) node->grad = tensor::BasicTensor<T>();
    }
  }
}

template <typename T>
void BasicVar<T>::ZeroGrad() const {
  CTXRL_CHECK(node_ != nullptr) << "ZeroGrad() of an undefined Var";
  node_->grad = tensor::BasicTensor<T>();
}

// not in RegisteredOps: it has no gradient to check
const OpDef kStopGradient("stop_gradient", /*registered=*/false);

template <typename T>
BasicVar<T> Detach(const BasicVar<T>& x) {
  if (!Tracing()) return BasicVar<T>::Constant(x.value());
  // traced: a view of x linked to it, so that a replay recomputes x first (a constant would
  // freeze x's traced value whenever nothing else reads x); NoGradScope gives it no gradient
  NoGradScope no_gradient;
  return MakeViewOp<T>(kStopGradient, x.value(), x, BackwardFn<T>());
}

std::vector<Var> Constants(const std::vector<tensor::Tensor>& tensors) {
  std::vector<Var> vars;
  vars.reserve(tensors.size());
  for (const tensor::Tensor& t : tensors) vars.push_back(Var::Constant(t));
  return vars;
}

NoGradScope::NoGradScope() : previous_(grad_enabled) { grad_enabled = false; }
NoGradScope::~NoGradScope() { grad_enabled = previous_; }
bool GradEnabled() { return grad_enabled; }

TracingScope::TracingScope() : previous_(tracing) { tracing = true; }
TracingScope::~TracingScope() { tracing = previous_; }
bool Tracing() { return tracing; }

template struct Node<float>;
template struct Node<double>;
template class BasicVar<float>;
template class BasicVar<double>;
template BasicVar<float> Detach<float>(const BasicVar<float>&);
template BasicVar<double> Detach<double>(const BasicVar<double>&);

}  // namespace ctxrl::autodiff
