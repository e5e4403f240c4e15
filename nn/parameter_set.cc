#include "nn/parameter_set.h"

#include "base/check.h"

namespace ctxrl::nn {

autodiff::Var ParameterSet::Add(const std::string& name, tensor::Tensor value) {
  for (const Entry& e : entries_) {
    CTXRL_CHECK(e.name != name) << "parameter '" << name << "' registered twice";
  }
  autodiff::Var var = autodiff::Var::Parameter(std::move(value), name);
  entries_.push_back({name, var});
  return var;
}

void ParameterSet::Extend(const std::string& prefix, const ParameterSet& child) {
  for (const Entry& e : child.entries_) {
    const std::string name = prefix.empty() ? e.name : prefix + "." + e.name;
    for (const Entry& mine : entries_) {
      CTXRL_CHECK(mine.name != name) << "parameter '" << name << "' registered twice";
    }
    entries_.push_back({name, e.var});
  }
}

std::vector<autodiff::Var> ParameterSet::vars() const {
  std::vector<autodiff::Var> out;
  out.reserve(entries_.size());
  for (const Entry& e : entries_) out.push_back(e.var);
  return out;
}

int64_t ParameterSet::NumElements() const {
  int64_t n = 0;
  for (const Entry& e : entries_) n += e.var.value().size();
  return n;
}

std::vector<std::string> ParameterSet::NamesWithGradient() const {
  std::vector<std::string> names;
  for (const Entry& e : entries_) {
    const tensor::Tensor& grad = e.var.grad();
    bool nonzero = false;
    for (int64_t i = 0; grad.defined() && i < grad.size() && !nonzero; ++i) nonzero = grad[i] != 0;
    if (nonzero) names.push_back(e.name);
  }
  return names;
}

void ParameterSet::ZeroGrad() const {
  for (const Entry& e : entries_) e.var.ZeroGrad();
}

}  // namespace ctxrl::nn
