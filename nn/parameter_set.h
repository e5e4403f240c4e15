// File: nn/parameter_set.h
//
// A module's trainable parameters, by name, in registration order. Optimizers, Polyak
// averaging, checkpoints and parameter counts all walk this list.
//
//   ParameterSet params;
//   Var w = params.Add("weight", UniformFanIn({256, 17}, /*fan_in=*/17, rng));
//   params.Extend("trunk", trunk.parameters());   // "trunk.weight", ...
#ifndef CTXRL_NN_PARAMETER_SET_H_
#define CTXRL_NN_PARAMETER_SET_H_

#include <string>
#include <utility>
#include <vector>

#include "autodiff/var.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {

class ParameterSet {
 public:
  struct Entry {
    std::string name;
    autodiff::Var var;
  };

  // Registers a new parameter holding `value`. REQUIRES: `name` not yet registered.
  autodiff::Var Add(const std::string& name, tensor::Tensor value);
  // Registers every parameter of `child` as "<prefix>.<name>" (the same Vars, not copies).
  void Extend(const std::string& prefix, const ParameterSet& child);

  const std::vector<Entry>& entries() const { return entries_; }
  std::vector<autodiff::Var> vars() const;
  int size() const { return static_cast<int>(entries_.size()); }
  // Total number of scalars.
  int64_t NumElements() const;
  // Drops every accumulated gradient.
  void ZeroGrad() const;
  // The names of the parameters whose accumulated gradient has a non-zero entry (which
  // parameters a backward pass reached), in registration order.
  std::vector<std::string> NamesWithGradient() const;

 private:
  std::vector<Entry> entries_;
};

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_PARAMETER_SET_H_
