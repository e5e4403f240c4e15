// File: rl/amago/graph_step.h
//
// A function of Vars written once and run eagerly or through the compiled path
// (autodiff/compiled_graph.h: traced once per list of input shapes, replayed into preallocated
// buffers, bit-identical to eager), returning tensor outputs of any shape. Unlike nn::LossStep,
// the backward pass and the optimizer step are separate calls, so that the agent can clip the
// global gradient norm and average its targets between them (AMAGO's order: backward, clip,
// Polyak, step), and output 0 may be a non-scalar when the function is only evaluated (value
// estimates, acting).
//
//   GraphStep loss(fn, /*compiled=*/true);
//   const std::vector<const Tensor*>& out = loss.Run(inputs);
//   loss.Backward(parameters);            // d out[0] / d parameters, overwritten
//   nn::ClipGradientNorm(parameters, 1.0);
//   adam.Step();
//
// Everything that varies between calls must be an input; parameters are read in place.
#ifndef CTXRL_RL_AMAGO_GRAPH_STEP_H_
#define CTXRL_RL_AMAGO_GRAPH_STEP_H_

#include <memory>
#include <vector>

#include "absl/types/span.h"
#include "autodiff/compiled_graph.h"
#include "autodiff/var.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {

class GraphStep {
 public:
  using Function = autodiff::CompiledGraph::Function;

  GraphStep(Function fn, bool compiled);

  // Runs the function on `inputs`; the outputs' values, valid until the next Run.
  const std::vector<tensor::Tensor>& Run(absl::Span<const tensor::Tensor> inputs);
  // After Run: back-propagates output 0 (REQUIRES: one element, depending on a parameter) and
  // leaves d output0 / d p in the gradient of every p of `parameters` (replacing what was
  // there; zero for a parameter it does not reach).
  void Backward(const std::vector<autodiff::Var>& parameters);

  bool compiled() const { return compiled_; }
  int num_traces() const { return graphs_.size(); }

 private:

  Function fn_;
  bool compiled_;
  autodiff::CompiledGraphCache graphs_;
  autodiff::CompiledGraph* last_graph_ = nullptr;  // of the last Run (compiled)
  std::vector<autodiff::Var> last_outputs_;        // of the last Run (eager)
  std::vector<tensor::Tensor> outputs_;            // of the last Run
};

}  // namespace ctxrl::rl::amago

#endif  // CTXRL_RL_AMAGO_GRAPH_STEP_H_
