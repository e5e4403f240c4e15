#include "rl/amago/graph_step.h"

#include <unordered_set>
#include <utility>

#include "base/check.h"

namespace ctxrl::rl::amago {

GraphStep::GraphStep(Function fn, bool compiled) : fn_(std::move(fn)), compiled_(compiled) {}

autodiff::CompiledGraph& GraphStep::GraphFor(absl::Span<const tensor::Tensor> inputs) {
  auto matches = [&](const autodiff::CompiledGraph& graph) {
    if (graph.num_inputs() != static_cast<int>(inputs.size())) return false;
    for (int i = 0; i < graph.num_inputs(); ++i) {
      if (graph.input(i).shape() != inputs[static_cast<size_t>(i)].shape()) return false;
    }
    return true;
  };
  if (last_graph_ != nullptr && matches(*last_graph_)) return *last_graph_;
  for (const auto& graph : graphs_) {
    if (matches(*graph)) return *graph;
  }
  std::vector<tensor::Shape> shapes;
  for (const tensor::Tensor& input : inputs) shapes.push_back(input.shape());
  graphs_.push_back(
      std::make_unique<autodiff::CompiledGraph>(autodiff::CompiledGraph::Trace(fn_, shapes)));
  return *graphs_.back();
}

const std::vector<tensor::Tensor>& GraphStep::Run(absl::Span<const tensor::Tensor> inputs) {
  outputs_.clear();
  if (compiled_) {
    last_graph_ = &GraphFor(inputs);
    const absl::Status status = last_graph_->Forward(inputs);
    CTXRL_CHECK(status.ok()) << status.message();  // GraphFor matched the shapes
    for (int i = 0; i < last_graph_->num_outputs(); ++i) {
      outputs_.push_back(last_graph_->output(i));
    }
    return outputs_;
  }
  std::vector<autodiff::Var> vars;
  vars.reserve(inputs.size());
  for (const tensor::Tensor& input : inputs) vars.push_back(autodiff::Var::Constant(input));
  last_outputs_ = fn_(vars);
  for (const autodiff::Var& out : last_outputs_) outputs_.push_back(out.value());
  return outputs_;
}

void GraphStep::Backward(const std::vector<autodiff::Var>& parameters) {
  if (compiled_) {
    CTXRL_CHECK(last_graph_ != nullptr) << "GraphStep::Backward before Run";
    last_graph_->Backward();
    // what the graph does not read gets no gradient, as in eager mode
    std::unordered_set<const void*> read;
    for (const autodiff::Var& p : last_graph_->parameters()) read.insert(p.node());
    for (const autodiff::Var& p : parameters) {
      if (read.count(p.node()) == 0) p.ZeroGrad();
    }
    return;
  }
  CTXRL_CHECK(!last_outputs_.empty()) << "GraphStep::Backward before Run";
  for (const autodiff::Var& p : parameters) p.ZeroGrad();
  last_outputs_[0].Backward();
  last_outputs_.clear();
}

}  // namespace ctxrl::rl::amago
