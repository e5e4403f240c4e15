// File: nn/loss_step.h
//
// A function of Vars written once (a loss, or what a loss needs without a gradient) and run
// either eagerly or through the compiled path (autodiff/compiled_graph.h): traced on the first
// call for the inputs' shapes, then replayed into preallocated buffers. Both modes give
// bit-identical values and gradients, so a learner can switch with a config flag. Every
// update's graph (SAC's critic, actor and temperature steps, a dynamics model, Amago's value
// and loss graphs) is a LossStep; nn/named_step.h gives it inputs and outputs by name.
//
//   LossStep critic([&](const std::vector<Var>& in) { return {Mse(q.Forward(in[0]), in[1])}; },
//                   /*compiled=*/true);
//   const absl::Span<const double> values = critic.Evaluate({x, y});  // outputs, as scalars
//   if (std::isfinite(values[0])) critic.Apply(adam);             // backward + step
//
// Everything that varies between calls must be an input (noise, masks, sampled batches);
// parameters are read in place, so optimizer steps are seen by the next call. Given inputs of
// new shapes, the compiled mode traces again (each trace is kept, one per shape list), so a
// changing batch size costs one trace per size, never a wrong result.
#ifndef CTXRL_NN_LOSS_STEP_H_
#define CTXRL_NN_LOSS_STEP_H_

#include <functional>
#include <memory>
#include <vector>

#include "absl/types/span.h"
#include "autodiff/compiled_graph.h"
#include "autodiff/var.h"
#include "nn/adam.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {

class LossStep {
 public:
  using Function = autodiff::CompiledGraph::Function;

  // `fn` returns the loss (one element) as output 0, then any metrics: scalars, or tensors of
  // any shape that the caller reads after Evaluate (a dynamics model's z, say). A function
  // that is only evaluated (never Applied nor back-propagated) may return any output 0.
  LossStep(Function fn, bool compiled);

  // Runs `fn` on `inputs` and returns its outputs' values (valid until the next Evaluate): a
  // one-element output's element, NaN for a larger one (read it with output()). Compiled, a
  // call on already-traced shapes allocates nothing.
  absl::Span<const double> Evaluate(absl::Span<const tensor::Tensor> inputs);
  // Output i of the last Evaluate, valid until the next Evaluate (Apply keeps it).
  const tensor::Tensor& output(int i) const;
  // After Evaluate: back-propagates output 0 into `optimizer`'s parameters (their gradients
  // are replaced) and applies one optimizer step.
  void Apply(Adam& optimizer);
  // The same for a loss that trains the parameters of several optimizers (one backward pass,
  // then each optimizer's step; e.g. an encoder and a dynamics model with their own rates).
  void Apply(absl::Span<Adam* const> optimizers);
  // After Evaluate, without an optimizer step: leaves d output0 / d p in the gradient of every
  // p of `parameters` (replacing what was there; zero for a parameter the function does not
  // reach), for a caller that clips or averages between the backward pass and its step.
  void Backward(absl::Span<const autodiff::Var> parameters);

  bool compiled() const { return compiled_; }
  // Traces made so far (compiled mode): one per distinct list of input shapes.
  int num_traces() const { return graphs_.size(); }

 private:
  // Back-propagates output 0 of the last Evaluate; eagerly, `zero` first clears the gradients
  // it would accumulate into.
  void BackwardPass(const std::function<void()>& zero);

  Function fn_;
  bool compiled_;
  autodiff::CompiledGraphCache graphs_;
  autodiff::CompiledGraph* last_graph_ = nullptr;  // of the last Evaluate (compiled)
  std::vector<autodiff::Var> last_outputs_;        // of the last Evaluate (eager)
  std::vector<tensor::Tensor> output_values_;      // of the last Evaluate (eager)
  std::vector<double> values_;                     // of the last Evaluate
};

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_LOSS_STEP_H_
