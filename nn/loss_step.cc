#include "nn/loss_step.h"

#include <limits>
#include <unordered_set>
#include <utility>

#include "base/check.h"

namespace ctxrl::nn {
namespace {

// What Evaluate reports of an output: its element if it has one, else NaN.
double Value(const tensor::Tensor& out) {
  return out.size() == 1 ? static_cast<double>(out[0]) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

LossStep::LossStep(Function fn, bool compiled)
    : fn_(fn), compiled_(compiled), graphs_(std::move(fn)) {}

absl::Span<const double> LossStep::Evaluate(absl::Span<const tensor::Tensor> inputs) {
  std::vector<double>& values = values_;
  values.clear();
  if (compiled_) {
    last_graph_ = &graphs_.For(inputs);
    const absl::Status status = last_graph_->Forward(inputs);
    CTXRL_CHECK(status.ok()) << status.message();  // For() matched the shapes
    for (int i = 0; i < last_graph_->num_outputs(); ++i) {
      values.push_back(Value(last_graph_->output(i)));
    }
    return values;
  }
  std::vector<autodiff::Var> vars;
  vars.reserve(inputs.size());
  for (const tensor::Tensor& input : inputs) vars.push_back(autodiff::Var::Constant(input));
  last_outputs_ = fn_(vars);
  output_values_.clear();
  for (size_t i = 0; i < last_outputs_.size(); ++i) {
    output_values_.push_back(last_outputs_[i].value());
    values.push_back(Value(output_values_.back()));
  }
  return values;
}

const tensor::Tensor& LossStep::output(int i) const {
  if (compiled_) {
    CTXRL_CHECK(last_graph_ != nullptr) << "LossStep::output before Evaluate";
    return last_graph_->output(i);
  }
  CTXRL_CHECK(i >= 0 && i < static_cast<int>(output_values_.size()))
      << "LossStep::output(" << i << ") of " << output_values_.size() << " outputs";
  return output_values_[static_cast<size_t>(i)];
}

void LossStep::Apply(Adam& optimizer) {
  Adam* const optimizers[] = {&optimizer};
  Apply(optimizers);
}

void LossStep::Apply(absl::Span<Adam* const> optimizers) {
  BackwardPass([&] {
    for (Adam* optimizer : optimizers) optimizer->ZeroGrad();
  });
  for (Adam* optimizer : optimizers) optimizer->Step();
}

void LossStep::Backward(absl::Span<const autodiff::Var> parameters) {
  BackwardPass([&] {
    for (const autodiff::Var& p : parameters) p.ZeroGrad();
  });
  if (!compiled_) return;
  // what the graph does not read gets no gradient, as in eager mode
  std::unordered_set<const void*> read;
  for (const autodiff::Var& p : last_graph_->parameters()) read.insert(p.node());
  for (const autodiff::Var& p : parameters) {
    if (read.count(p.node()) == 0) p.ZeroGrad();
  }
}

void LossStep::BackwardPass(const std::function<void()>& zero) {
  if (compiled_) {
    CTXRL_CHECK(last_graph_ != nullptr) << "LossStep: a backward pass before Evaluate";
    CTXRL_CHECK(last_graph_->output(0).size() == 1)
        << "LossStep loss (output 0) is " << last_graph_->output(0).ShapeString();
    last_graph_->Backward();  // overwrites the gradients: no ZeroGrad
    return;
  }
  CTXRL_CHECK(!last_outputs_.empty()) << "LossStep: a backward pass before Evaluate";
  CTXRL_CHECK(last_outputs_[0].value().size() == 1)
      << "LossStep loss (output 0) is " << last_outputs_[0].ShapeString();
  zero();
  last_outputs_[0].Backward();
  last_outputs_.clear();
}

}  // namespace ctxrl::nn
