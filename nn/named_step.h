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
// The positional lists that compiled graphs take are made here, once, from Fields(). The last
// field may be a std::vector<T> of any length (an encoder's inputs, a method's conditioning
// tensors): it holds the rest of the list.
#ifndef CTXRL_NN_NAMED_STEP_H_
#define CTXRL_NN_NAMED_STEP_H_

#include <algorithm>
#include <cstddef>
#include <functional>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "absl/types/span.h"
#include "autodiff/var.h"
#include "nn/adam.h"
#include "nn/loss_step.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {

namespace named_step_internal {

template <typename Field, typename T>
constexpr bool kIsList = std::is_same_v<std::decay_t<Field>, std::vector<T>>;

}  // namespace named_step_internal

// The fields of `named` in Fields() order (a list field's elements in turn) in `out`.
template <typename Named, typename T>
void FlattenFields(Named named, std::vector<T>& out) {
  out.clear();
  std::apply(
      [&](auto&... field) {
        const auto append = [&](auto& f) {
          if constexpr (named_step_internal::kIsList<decltype(f), T>) {
            out.insert(out.end(), f.begin(), f.end());
          } else {
            out.push_back(f);
          }
        };
        (append(field), ...);
      },
      named.Fields());
}

// A Named whose fields are `flat`'s elements from `offset` on, in Fields() order; a list field
// (the last) takes the rest. REQUIRES: at least one element per single field.
template <typename Named, typename T>
Named UnflattenFields(const std::vector<T>& flat, size_t offset = 0) {
  Named named;
  std::apply(
      [&](auto&... field) {
        const auto take = [&](auto& f) {
          if constexpr (named_step_internal::kIsList<decltype(f), T>) {
            f.assign(flat.begin() + static_cast<std::ptrdiff_t>(std::min(offset, flat.size())),
                     flat.end());
            offset = flat.size();
          } else {
            f = flat.at(offset++);
          }
        };
        (take(field), ...);
      },
      named.Fields());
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
    const size_t num_outputs = step_.Evaluate(flat_inputs_).size();
    flat_outputs_.clear();
    for (size_t i = 0; i < num_outputs; ++i) {
      flat_outputs_.push_back(step_.output(static_cast<int>(i)));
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
  LossStep step_;
  std::vector<tensor::Tensor> flat_inputs_, flat_outputs_;  // reused: a replay allocates nothing
  Outputs<tensor::Tensor> outputs_;
};

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_NAMED_STEP_H_
