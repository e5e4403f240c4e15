#include "nn/loss_step.h"

#include <utility>

#include "base/check.h"

namespace ctxrl::nn {

LossStep::LossStep(Function fn, bool compiled) : fn_(std::move(fn)), compiled_(compiled) {}

autodiff::CompiledGraph& LossStep::GraphFor(absl::Span<const tensor::Tensor> inputs) {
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

absl::Span<const double> LossStep::Evaluate(absl::Span<const tensor::Tensor> inputs) {
  std::vector<double>& values = values_;
  values.clear();
  if (compiled_) {
    last_graph_ = &GraphFor(inputs);
    const absl::Status status = last_graph_->Forward(inputs);
    CTXRL_CHECK(status.ok()) << status.message();  // GraphFor matched the shapes
    for (int i = 0; i < last_graph_->num_outputs(); ++i) {
      const tensor::Tensor& out = last_graph_->output(i);
      CTXRL_CHECK_EQ(out.size(), 1) << "LossStep output " << i << " is " << out.ShapeString();
      values.push_back(out[0]);
    }
    return values;
  }
  std::vector<autodiff::Var> vars;
  vars.reserve(inputs.size());
  for (const tensor::Tensor& input : inputs) vars.push_back(autodiff::Var::Constant(input));
  last_outputs_ = fn_(vars);
  for (size_t i = 0; i < last_outputs_.size(); ++i) {
    CTXRL_CHECK_EQ(last_outputs_[i].value().size(), 1)
        << "LossStep output " << i << " is " << last_outputs_[i].ShapeString();
    values.push_back(last_outputs_[i].value()[0]);
  }
  return values;
}

void LossStep::Apply(Adam& optimizer) {
  if (compiled_) {
    CTXRL_CHECK(last_graph_ != nullptr) << "LossStep::Apply before Evaluate";
    last_graph_->Backward();  // overwrites the gradients: no ZeroGrad
  } else {
    CTXRL_CHECK(!last_outputs_.empty()) << "LossStep::Apply before Evaluate";
    optimizer.ZeroGrad();
    last_outputs_[0].Backward();
    last_outputs_.clear();
  }
  optimizer.Step();
}

}  // namespace ctxrl::nn
