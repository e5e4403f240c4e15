#include "rl/amago/graph_step.h"

#include <unordered_set>
#include <utility>

#include "base/check.h"

namespace ctxrl::rl::amago {

GraphStep::GraphStep(Function fn, bool compiled)
    : fn_(fn), compiled_(compiled), graphs_(std::move(fn)) {}

const std::vector<tensor::Tensor>& GraphStep::Run(absl::Span<const tensor::Tensor> inputs) {
  outputs_.clear();
  if (compiled_) {
    last_graph_ = &graphs_.For(inputs);
    const absl::Status status = last_graph_->Forward(inputs);
    CTXRL_CHECK(status.ok()) << status.message();  // For() matched the shapes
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
