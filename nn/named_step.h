// File: nn/named_step.h
//
// A LossStep (nn/loss_step.h) whose inputs and outputs are named. A step's inputs and outputs
// are each a struct template over the element type — autodiff::Var inside the function,
// tensor::Tensor outside — whose Fields() ties its members in one fixed order:
//
//   template <typename T>
//   struct RegressionInputs {
//     T x, y;
//     auto Fields() { return std::tie(x, y); }
//   };
//   template <typename T>
//   struct RegressionOutputs {
//     T loss, prediction;  // the first field is the loss
//     auto Fields() { return std::tie(loss, prediction); }
//   };
//   NamedStep<RegressionInputs, RegressionOutputs> step(
//       [&](const RegressionInputs<Var>& in) -> RegressionOutputs<Var> {
//         const Var p = net.Forward(in.x);
//         return {Mse(p, in.y), p};
//       },
//       /*compiled=*/true);
//   const RegressionOutputs<Tensor>& out = step.Run({x, y});
//   step.Apply(adam);
//
// The positional lists that compiled graphs take are made here, once, from Fields().
#ifndef CTXRL_NN_NAMED_STEP_H_
#define CTXRL_NN_NAMED_STEP_H_

#include <cstddef>
#include <functional>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/types/span.h"
#include "autodiff/var.h"
#include "nn/adam.h"
#include "nn/loss_step.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {

// The fields of `named` in Fields() order, appended to `out` (cleared first).
template <typename Named, typename T>
void FlattenFields(Named named, std::vector<T>& out) {
  out.clear();
  std::apply([&](auto&... field) { (out.push_back(field), ...); }, named.Fields());
}

// A Named whose fields are `flat`'s elements from `offset` on, in Fields() order. REQUIRES: at
// least as many elements as fields.
template <typename Named, typename T>
Named UnflattenFields(const std::vector<T>& flat, size_t offset = 0) {
  Named named;
  std::apply([&](auto&... field) { ((field = flat.at(offset++)), ...); }, named.Fields());
  return named;
}

template <template <typename> class Inputs, template <typename> class Outputs>
class NamedStep {
 public:
  using Function = std::function<Outputs<autodiff::Var>(const Inputs<autodiff::Var>&)>;

  NamedStep(Function fn, bool compiled)
      : step_(
            [fn = std::move(fn)](const std::vector<autodiff::Var>& flat) {
              std::vector<autodiff::Var> out;
              FlattenFields(fn(UnflattenFields<Inputs<autodiff::Var>>(flat)), out);
              return out;
            },
            compiled) {}

  // Runs the function on `inputs`; its outputs' values by name, valid until the next Run.
  const Outputs<tensor::Tensor>& Run(const Inputs<tensor::Tensor>& inputs) {
    FlattenFields(inputs, flat_inputs_);
    step_.Evaluate(flat_inputs_);
    flat_outputs_.clear();
    for (int i = 0; i < NumFields<Outputs<tensor::Tensor>>(); ++i) {
      flat_outputs_.push_back(step_.output(i));
    }
    outputs_ = UnflattenFields<Outputs<tensor::Tensor>>(flat_outputs_);
    return outputs_;
  }

  // After Run, as LossStep's: back-propagates the first output (the loss) and steps.
  void Apply(Adam& optimizer) { step_.Apply(optimizer); }
  void Apply(absl::Span<Adam* const> optimizers) { step_.Apply(optimizers); }
  void Backward(absl::Span<const autodiff::Var> parameters) { step_.Backward(parameters); }

  bool compiled() const { return step_.compiled(); }
  int num_traces() const { return step_.num_traces(); }

 private:
  template <typename Named>
  static constexpr int NumFields() {
    return static_cast<int>(std::tuple_size_v<decltype(std::declval<Named&>().Fields())>);
  }

  LossStep step_;
  std::vector<tensor::Tensor> flat_inputs_, flat_outputs_;  // reused: a replay allocates nothing
  Outputs<tensor::Tensor> outputs_;
};

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_NAMED_STEP_H_
