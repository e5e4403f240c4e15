#include "nn/adam.h"

#include <cmath>

#include "base/check.h"
#include "tensor/exact_math.h"

namespace ctxrl::nn {

Adam::Adam(std::vector<autodiff::Var> parameters, const AdamOptions& options)
    : parameters_(std::move(parameters)), options_(options) {
  for (const autodiff::Var& p : parameters_) {
    CTXRL_CHECK(p.requires_grad()) << "Adam given a parameter that requires no gradient: '"
                                   << p.name() << "' " << p.ShapeString();
    state_.push_back({tensor::Tensor::Zeros(p.shape()), tensor::Tensor::Zeros(p.shape()), 0});
  }
}

void Adam::Step() {
  const float lr = static_cast<float>(options_.learning_rate);
  const float b1 = static_cast<float>(options_.beta1), b2 = static_cast<float>(options_.beta2);
  const float eps = static_cast<float>(options_.epsilon);
  const float decay = static_cast<float>(1.0 - options_.learning_rate * options_.weight_decay);
  for (size_t i = 0; i < parameters_.size(); ++i) {
    const tensor::Tensor& g = parameters_[i].grad();
    if (!g.defined()) continue;
    State& s = state_[i];
    ++s.step;
    const float c1 = 1.0f - static_cast<float>(std::pow(options_.beta1, s.step));
    const float c2 = 1.0f - static_cast<float>(std::pow(options_.beta2, s.step));
    auto p = parameters_[i].value().array();
    auto m = s.m.array();
    auto v = s.v.array();
    m = b1 * m + (1.0f - b1) * g.array();
    v = b2 * v + (1.0f - b2) * g.array().square();
    if (options_.weight_decay != 0.0) p *= decay;
    // torch: p -= lr/c1 · m / (sqrt(v)/sqrt(c2) + eps)
    p -= (lr / c1) * m / (v.unaryExpr(tensor::ExactSqrt()) / std::sqrt(c2) + eps);
  }
}

void Adam::ZeroGrad() {
  for (const autodiff::Var& p : parameters_) p.ZeroGrad();
}

}  // namespace ctxrl::nn
