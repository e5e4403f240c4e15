#include "nn/adam.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "base/check.h"
#include "tensor/exact_math.h"

namespace ctxrl::nn {
namespace {

// Adam's arrays are read in chunks of this many floats (their five chunks: 20 KB of L1)
constexpr int64_t kChunk = 1024;

tensor::Tensor::ArrayMap Segment(const tensor::Tensor& t, int64_t begin, int64_t n) {
  return tensor::Tensor::ArrayMap(t.data() + begin, n);
}

}  // namespace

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
    const float step_size = lr / c1, root_c2 = std::sqrt(c2);
    // in chunks that stay in L1, so that the four passes below read the (large) arrays from
    // memory once rather than four times; elementwise, so the same numbers
    const int64_t size = g.size();
    for (int64_t begin = 0; begin < size; begin += kChunk) {
      const int64_t n = std::min(kChunk, size - begin);
      auto p = Segment(parameters_[i].value(), begin, n);
      auto m = Segment(s.m, begin, n);
      auto v = Segment(s.v, begin, n);
      const auto gc = Segment(g, begin, n);
      m = b1 * m + (1.0f - b1) * gc;
      v = b2 * v + (1.0f - b2) * gc.square();
      if (options_.weight_decay != 0.0) p *= decay;
      // torch: p -= lr/c1 · m / (sqrt(v)/sqrt(c2) + eps)
      p -= step_size * m / (v.unaryExpr(tensor::ExactSqrt()) / root_c2 + eps);
    }
  }
}

void Adam::ZeroGrad() {
  for (const autodiff::Var& p : parameters_) p.ZeroGrad();
}

}  // namespace ctxrl::nn
