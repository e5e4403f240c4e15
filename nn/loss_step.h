// File: nn/loss_step.h
//
// One optimisation step of a loss written once, as a function of Vars, and run either eagerly
// or through the compiled path (autodiff/compiled_graph.h): traced on the first call for the
// inputs' shapes, then replayed into preallocated buffers. Both modes give bit-identical
// values and gradients, so a learner can switch with a config flag. Every method's update
// (SAC's critic, actor and temperature steps, a dynamics model) is a LossStep.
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
  // any shape that the caller reads after Evaluate (a dynamics model's z, say).
  LossStep(Function fn, bool compiled);

  // Runs `fn` on `inputs` and returns its outputs' values (valid until the next Evaluate): a
  // one-element output's element, NaN for a larger one (read it with output()). Compiled, a
  // call on already-traced shapes allocates nothing. REQUIRES: output 0 has one element.
  absl::Span<const double> Evaluate(absl::Span<const tensor::Tensor> inputs);
  // Output i of the last Evaluate, valid until the next Evaluate (Apply keeps it).
  const tensor::Tensor& output(int i) const;
  // After Evaluate: back-propagates output 0 into `optimizer`'s parameters (their gradients
  // are replaced) and applies one optimizer step.
  void Apply(Adam& optimizer);
  // The same for a loss that trains the parameters of several optimizers (one backward pass,
  // then each optimizer's step; e.g. an encoder and a dynamics model with their own rates).
  void Apply(absl::Span<Adam* const> optimizers);

  bool compiled() const { return compiled_; }
  // Traces made so far (compiled mode): one per distinct list of input shapes.
  int num_traces() const { return graphs_.size(); }

 private:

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
