#include "autodiff/compiled_graph.h"

#include <algorithm>
#include <unordered_set>

#include "absl/strings/str_cat.h"
#include "autodiff/op.h"
#include "base/check.h"

namespace ctxrl::autodiff {
namespace {

// every node the outputs depend on, inputs before users (explicit stack, as in Backward)
template <typename T>
std::vector<std::shared_ptr<Node<T>>> AllNodes(const std::vector<std::shared_ptr<Node<T>>>& roots) {
  std::vector<std::shared_ptr<Node<T>>> order;
  std::unordered_set<Node<T>*> visited;
  std::vector<std::pair<std::shared_ptr<Node<T>>, size_t>> stack;
  for (const auto& root : roots) {
    if (!visited.insert(root.get()).second) continue;
    stack.emplace_back(root, 0);
    while (!stack.empty()) {
      auto& [node, next] = stack.back();
      if (next < node->inputs.size()) {
        const std::shared_ptr<Node<T>>& input = node->inputs[next++];
        if (visited.insert(input.get()).second) stack.emplace_back(input, 0);
        continue;
      }
      order.push_back(node);
      stack.pop_back();
    }
  }
  return order;
}

}  // namespace

template <typename T>
BasicCompiledGraph<T> BasicCompiledGraph<T>::Trace(const Function& fn,
                                                    const std::vector<tensor::Shape>& input_shapes) {
  BasicCompiledGraph graph;
  std::vector<BasicVar<T>> inputs;
  for (const tensor::Shape& shape : input_shapes) {
    inputs.push_back(BasicVar<T>::Constant(tensor::BasicTensor<T>::Zeros(shape)));
    graph.inputs_.push_back(inputs.back().shared_node());
  }
  std::vector<BasicVar<T>> outputs;
  {
    TracingScope tracing;
    outputs = fn(inputs);
  }
  CTXRL_CHECK(!outputs.empty()) << "CompiledGraph::Trace: the function returned no outputs";
  for (const BasicVar<T>& out : outputs) graph.outputs_.push_back(out.shared_node());
  const std::vector<std::shared_ptr<Node<T>>> nodes = AllNodes(graph.outputs_);
  std::unordered_set<Node<T>*> reached_by_gradient;  // nodes some backward rule writes into
  for (const auto& node : nodes) {
    if (node->op == nullptr) continue;
    CTXRL_CHECK(node->forward || node->is_view)
        << "op " << node->op->name << " was not traced (created outside the traced function?)";
    graph.forward_schedule_.push_back(node);
    if (node->requires_grad) {
      graph.backward_schedule_.push_back(node);
      for (const auto& input : node->inputs) reached_by_gradient.insert(input.get());
    }
  }
  // a parameter read only under NoGradScope (a target network's input, say) is not one of this
  // graph's: Backward must leave its gradient alone
  for (const auto& node : nodes) {
    if (node->op == nullptr && node->requires_grad && reached_by_gradient.count(node.get()) > 0) {
      graph.parameters_.push_back(node);
    }
  }
  std::reverse(graph.backward_schedule_.begin(), graph.backward_schedule_.end());
  return graph;
}

template <typename T>
absl::Status BasicCompiledGraph<T>::Forward(absl::Span<const tensor::BasicTensor<T>> inputs) {
  if (inputs.size() != inputs_.size()) {
    return absl::InvalidArgumentError(absl::StrCat("compiled graph traced with ", inputs_.size(),
                                                   " inputs, given ", inputs.size()));
  }
  for (size_t i = 0; i < inputs.size(); ++i) {
    if (inputs[i].shape() != inputs_[i]->value.shape()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "compiled graph input ", i, " was traced with shape ", inputs_[i]->value.ShapeString(),
          " but given ", inputs[i].ShapeString(), "; trace a new graph for new shapes"));
    }
  }
  for (size_t i = 0; i < inputs.size(); ++i) inputs_[i]->value.CopyFrom(inputs[i]);
  Forward();
  return absl::OkStatus();
}

template <typename T>
void BasicCompiledGraph<T>::Forward() {
  for (const auto& node : forward_schedule_) {
    if (node->is_view) continue;  // aliases its input's buffer, which was just recomputed
    node->forward(OpInputs<T>(absl::MakeConstSpan(node->inputs)), node->value);
  }
}

template <typename T>
void BasicCompiledGraph<T>::Backward() {
  Node<T>& root = *outputs_[0];
  CTXRL_CHECK_EQ(root.value.size(), 1)
      << "CompiledGraph::Backward needs a scalar output 0, got " << root.value.ShapeString();
  CTXRL_CHECK(root.requires_grad) << "CompiledGraph::Backward: output 0 depends on no parameter";
  // gradients are overwritten: zero in place what earlier replays allocated
  for (const auto& node : backward_schedule_) {
    if (node->grad.defined()) node->grad.SetZero();
  }
  for (const auto& p : parameters_) {
    if (p->grad.defined()) p->grad.SetZero();
  }
  if (!root.grad.defined()) root.grad = tensor::BasicTensor<T>::Zeros(root.value.shape());
  root.grad.Fill(T(1));
  for (const auto& node : backward_schedule_) {
    if (!node->grad.defined()) continue;  // no path from output 0
    const auto inputs = absl::MakeConstSpan(node->inputs);
    GradSink<T> sink(inputs);
    node->backward(OpInputs<T>(inputs), node->value, node->grad, sink);
  }
}

template <typename T>
const tensor::BasicTensor<T>& BasicCompiledGraph<T>::input(int i) const {
  CTXRL_CHECK(i >= 0 && i < num_inputs()) << "input " << i << " of " << num_inputs();
  return inputs_[static_cast<size_t>(i)]->value;
}

template <typename T>
const tensor::BasicTensor<T>& BasicCompiledGraph<T>::output(int i) const {
  CTXRL_CHECK(i >= 0 && i < num_outputs()) << "output " << i << " of " << num_outputs();
  return outputs_[static_cast<size_t>(i)]->value;
}

template <typename T>
std::vector<BasicVar<T>> BasicCompiledGraph<T>::parameters() const {
  std::vector<BasicVar<T>> out;
  for (const auto& p : parameters_) out.emplace_back(p);
  return out;
}

template class BasicCompiledGraph<float>;
template class BasicCompiledGraph<double>;

}  // namespace ctxrl::autodiff
