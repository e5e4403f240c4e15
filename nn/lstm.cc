#include "nn/lstm.h"

#include <string>

#include "autodiff/ops/activation.h"
#include "autodiff/ops/arithmetic.h"
#include "autodiff/ops/matmul.h"
#include "autodiff/ops/shape.h"
#include "base/check.h"
#include "nn/init.h"
#include "nn/internal/lstm_layer.h"
#include "nn/internal/rows_view.h"
#include "nn/linear.h"

namespace ctxrl::nn {

template <typename T>
autodiff::BasicVar<T> StackSteps(const std::vector<autodiff::BasicVar<T>>& steps) {
  CTXRL_CHECK(!steps.empty()) << "StackSteps of no steps";
  std::vector<autodiff::BasicVar<T>> parts;
  parts.reserve(steps.size());
  for (const autodiff::BasicVar<T>& s : steps) {
    CTXRL_CHECK_EQ(s.rank(), 2) << "a step must be [batch, features], got " << s.ShapeString();
    parts.push_back(autodiff::Reshape(s, {s.dim(0), 1, s.dim(1)}));
  }
  return parts.size() == 1 ? parts[0] : autodiff::Concat(parts, 1);
}

template <typename T>
LstmOutput<T> LstmForward(const std::vector<LstmLayerWeights<T>>& layers,
                          const autodiff::BasicVar<T>& x, const LstmState<T>& initial) {
  using V = autodiff::BasicVar<T>;
  CTXRL_CHECK(!layers.empty()) << "LstmForward with no layers";
  CTXRL_CHECK(x.rank() == 3 && x.dim(1) >= 1)
      << "LSTM input must be [batch, time, features], got " << x.ShapeString();
  CTXRL_CHECK(initial.h.empty() || initial.h.size() == layers.size())
      << "LSTM initial h has " << initial.h.size() << " layers, the stack " << layers.size();
  CTXRL_CHECK(initial.c.empty() || initial.c.size() == layers.size())
      << "LSTM initial c has " << initial.c.size() << " layers, the stack " << layers.size();
  const int64_t batch = x.dim(0), time = x.dim(1);
  LstmOutput<T> out;
  V input = autodiff::Permute(x, {1, 0, 2});  // time-major
  for (size_t l = 0; l < layers.size(); ++l) {
    const LstmLayerWeights<T>& w = layers[l];
    const int64_t hidden = w.w_hh.dim(1);
    CTXRL_CHECK(w.w_hh.rank() == 2 && w.w_hh.dim(0) == 4 * hidden && w.w_ih.rank() == 2 &&
                w.w_ih.dim(0) == 4 * hidden && w.w_ih.dim(1) == input.dim(2))
        << "LSTM layer " << l << ": input "
        << (l == 0 ? x.ShapeString() : "[" + std::to_string(input.dim(2)) + " wide]") << ", w_ih "
        << w.w_ih.ShapeString() << ", w_hh " << w.w_hh.ShapeString();
    V bias = w.b_ih;
    if (w.b_hh.defined()) bias = bias.defined() ? bias + w.b_hh : w.b_hh;
    // every step's input projection in one GEMM, then the whole time loop in one op
    // (nn/internal/lstm_layer.h); time-major, so that each step is a contiguous [batch, ·]
    const V projected = LinearForward(input, w.w_ih, bias);
    const V h = initial.h.empty() ? V() : initial.h[l];
    const V c = initial.c.empty() ? V() : initial.c[l];
    for (const V* s : {&h, &c}) {
      CTXRL_CHECK(!s->defined() || (s->rank() == 2 && s->dim(0) == batch && s->dim(1) == hidden))
          << "LSTM layer " << l << " initial state " << s->ShapeString() << ", want [" << batch
          << ", " << hidden << "]";
    }
    const V states = internal::LstmLayer(projected, w.w_hh, h, c);  // h_0 … h_{T−1}, c_{T−1}
    out.h.push_back(autodiff::Reshape(internal::RowsView(states, time - 1, 1), {batch, hidden}));
    out.c.push_back(autodiff::Reshape(internal::RowsView(states, time, 1), {batch, hidden}));
    input = internal::RowsView(states, 0, time);
  }
  out.sequence = autodiff::Permute(input, {1, 0, 2});
  return out;
}

#define CTXRL_NN_INSTANTIATE_LSTM(T)                                                    \
  template autodiff::BasicVar<T> StackSteps(const std::vector<autodiff::BasicVar<T>>&); \
  template LstmOutput<T> LstmForward(const std::vector<LstmLayerWeights<T>>&,           \
                                     const autodiff::BasicVar<T>&, const LstmState<T>&);
CTXRL_NN_INSTANTIATE_LSTM(float)
CTXRL_NN_INSTANTIATE_LSTM(double)
#undef CTXRL_NN_INSTANTIATE_LSTM

Lstm::Lstm(int64_t input, int64_t hidden, int layers, Rng& rng) : input_(input), hidden_(hidden) {
  CTXRL_CHECK(input > 0 && hidden > 0 && layers > 0)
      << "Lstm(" << input << ", " << hidden << ", " << layers << ")";
  for (int l = 0; l < layers; ++l) {
    const std::string s = std::to_string(l);
    const int64_t in = l == 0 ? input : hidden;
    LstmLayerWeights<float> w;
    w.w_ih = parameters_.Add("weight_ih_l" + s, UniformFanIn({4 * hidden, in}, hidden, rng));
    w.w_hh = parameters_.Add("weight_hh_l" + s, UniformFanIn({4 * hidden, hidden}, hidden, rng));
    w.b_ih = parameters_.Add("bias_ih_l" + s, UniformFanIn({4 * hidden}, hidden, rng));
    w.b_hh = parameters_.Add("bias_hh_l" + s, UniformFanIn({4 * hidden}, hidden, rng));
    weights_.push_back(w);
  }
}

LstmOutput<float> Lstm::Forward(const autodiff::Var& x, const LstmState<float>& initial) const {
  return LstmForward(weights_, x, initial);
}

LstmOutput<float> Lstm::Forward(const std::vector<autodiff::Var>& steps,
                                const LstmState<float>& initial) const {
  return LstmForward(weights_, StackSteps(steps), initial);
}

}  // namespace ctxrl::nn
