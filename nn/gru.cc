#include "nn/gru.h"

#include <string>

#include "autodiff/ops/activation.h"
#include "autodiff/ops/arithmetic.h"
#include "autodiff/ops/matmul.h"
#include "autodiff/ops/shape.h"
#include "base/check.h"
#include "nn/init.h"
#include "nn/linear.h"
#include "nn/lstm.h"

namespace ctxrl::nn {

template <typename T>
autodiff::BasicVar<T> KeepFromReset(const tensor::BasicTensor<T>& reset) {
  CTXRL_CHECK_EQ(reset.rank(), 2) << "GRU reset mask " << reset.ShapeString();
  tensor::BasicTensor<T> keep = tensor::BasicTensor<T>::Empty({reset.dim(0), reset.dim(1), 1});
  for (int64_t i = 0; i < reset.size(); ++i) keep[i] = reset[i] != T(0) ? T(0) : T(1);
  return autodiff::BasicVar<T>::Constant(keep);
}

template <typename T>
GruOutput<T> GruForward(const std::vector<GruLayerWeights<T>>& layers,
                        const autodiff::BasicVar<T>& x,
                        const std::vector<autodiff::BasicVar<T>>& initial,
                        const autodiff::BasicVar<T>& keep) {
  using V = autodiff::BasicVar<T>;
  CTXRL_CHECK(!layers.empty()) << "GruForward with no layers";
  CTXRL_CHECK(x.rank() == 3 && x.dim(1) >= 1)
      << "GRU input must be [batch, time, features], got " << x.ShapeString();
  CTXRL_CHECK(initial.empty() || initial.size() == layers.size())
      << "GRU initial state has " << initial.size() << " layers, the stack " << layers.size();
  const int64_t batch = x.dim(0), time = x.dim(1);
  bool carried = false;  // whether any layer starts from a state (else step 0 starts from zero)
  for (const V& h : initial) carried = carried || h.defined();
  // keep_t as [batch, 1], shared by the layers, where a state is there to multiply
  std::vector<V> keeps(static_cast<size_t>(time));
  if (keep.defined()) {
    CTXRL_CHECK(keep.shape() == tensor::Shape({batch, time, 1}))
        << "GRU keep mask " << keep.ShapeString() << " for input " << x.ShapeString();
    for (int64_t t = carried ? 0 : 1; t < time; ++t) {
      keeps[static_cast<size_t>(t)] =
          autodiff::Reshape(autodiff::Slice(keep, 1, t, 1), {batch, 1});
    }
  }
  GruOutput<T> out;
  V input = x;
  for (size_t l = 0; l < layers.size(); ++l) {
    const GruLayerWeights<T>& w = layers[l];
    const int64_t hidden = w.w_hh.dim(1);
    CTXRL_CHECK(w.w_hh.rank() == 2 && w.w_hh.dim(0) == 3 * hidden && w.w_ih.rank() == 2 &&
                w.w_ih.dim(0) == 3 * hidden && w.w_ih.dim(1) == input.dim(2))
        << "GRU layer " << l << ": input " << input.ShapeString() << ", w_ih "
        << w.w_ih.ShapeString() << ", w_hh " << w.w_hh.ShapeString();
    // every step's input projection (with b_ih) in one GEMM: [batch, time, 3·hidden]
    const V projected = LinearForward(input, w.w_ih, w.b_ih);
    V h = initial.empty() ? V() : initial[l];
    CTXRL_CHECK(!h.defined() || (h.rank() == 2 && h.dim(0) == batch && h.dim(1) == hidden))
        << "GRU layer " << l << " initial state " << h.ShapeString();
    std::vector<V> hs;
    hs.reserve(static_cast<size_t>(time));
    for (int64_t t = 0; t < time; ++t) {
      const V xt = autodiff::Reshape(autodiff::Slice(projected, 1, t, 1), {batch, 3 * hidden});
      const std::vector<V> xg = autodiff::Split(xt, 1, {2 * hidden, hidden});
      if (h.defined() && keeps[static_cast<size_t>(t)].defined()) {
        h = h * keeps[static_cast<size_t>(t)];
      }
      // recurrent part: h·W_hhᵀ + b_hh, or just b_hh from a zero state
      V hg;
      if (h.defined()) {
        hg = autodiff::MatMul(h, w.w_hh, false, /*transpose_b=*/true);
        if (w.b_hh.defined()) hg = hg + w.b_hh;
      } else if (w.b_hh.defined()) {
        hg = autodiff::Reshape(w.b_hh, {1, 3 * hidden});
      }
      V rz = xg[0], hn;
      if (hg.defined()) {
        const std::vector<V> hgs = autodiff::Split(hg, 1, {2 * hidden, hidden});
        rz = rz + hgs[0];
        hn = hgs[1];
      }
      const std::vector<V> gates = autodiff::Split(autodiff::Sigmoid(rz), 1, {hidden, hidden});
      const V& r = gates[0];
      const V& z = gates[1];
      const V n = autodiff::Tanh(hn.defined() ? xg[1] + r * hn : xg[1]);
      // h' = (1 - z) n + z h = n + z·(h − n); from zero: n - z n
      h = h.defined() ? n + z * (h - n) : n - z * n;
      hs.push_back(h);
    }
    out.h.push_back(h);
    input = StackSteps(hs);
  }
  out.sequence = input;
  return out;
}

template autodiff::BasicVar<float> KeepFromReset(const tensor::BasicTensor<float>&);
template autodiff::BasicVar<double> KeepFromReset(const tensor::BasicTensor<double>&);
template GruOutput<float> GruForward(const std::vector<GruLayerWeights<float>>&,
                                     const autodiff::BasicVar<float>&,
                                     const std::vector<autodiff::BasicVar<float>>&,
                                     const autodiff::BasicVar<float>&);
template GruOutput<double> GruForward(const std::vector<GruLayerWeights<double>>&,
                                      const autodiff::BasicVar<double>&,
                                      const std::vector<autodiff::BasicVar<double>>&,
                                      const autodiff::BasicVar<double>&);

Gru::Gru(int64_t input, int64_t hidden, int layers, Rng& rng) : input_(input), hidden_(hidden) {
  CTXRL_CHECK(input > 0 && hidden > 0 && layers > 0)
      << "Gru(" << input << ", " << hidden << ", " << layers << ")";
  for (int l = 0; l < layers; ++l) {
    const std::string s = std::to_string(l);
    const int64_t in = l == 0 ? input : hidden;
    GruLayerWeights<float> w;
    w.w_ih = parameters_.Add("weight_ih_l" + s, UniformFanIn({3 * hidden, in}, hidden, rng));
    w.w_hh = parameters_.Add("weight_hh_l" + s, UniformFanIn({3 * hidden, hidden}, hidden, rng));
    w.b_ih = parameters_.Add("bias_ih_l" + s, UniformFanIn({3 * hidden}, hidden, rng));
    w.b_hh = parameters_.Add("bias_hh_l" + s, UniformFanIn({3 * hidden}, hidden, rng));
    weights_.push_back(w);
  }
}

GruOutput<float> Gru::Forward(const autodiff::Var& x, const std::vector<autodiff::Var>& state,
                              const tensor::Tensor* reset) const {
  if (reset == nullptr) return GruForward(weights_, x, state);
  CTXRL_CHECK(reset->rank() == 2 && reset->dim(0) == x.dim(0) && x.rank() == 3 &&
              reset->dim(1) == x.dim(1))
      << "GRU reset mask " << reset->ShapeString() << " for input " << x.ShapeString();
  return GruForward(weights_, x, state, KeepFromReset(*reset));
}

std::vector<autodiff::Var> Gru::Step(const autodiff::Var& x,
                                     const std::vector<autodiff::Var>& state,
                                     const tensor::Tensor* done) const {
  CTXRL_CHECK_EQ(x.rank(), 2) << "Gru::Step input must be [batch, input], got " << x.ShapeString();
  const autodiff::Var x3 = autodiff::Reshape(x, {x.dim(0), 1, x.dim(1)});
  if (done == nullptr) return GruForward(weights_, x3, state).h;
  CTXRL_CHECK(done->rank() == 1 && done->dim(0) == x.dim(0))
      << "Gru::Step done mask " << done->ShapeString() << " for input " << x.ShapeString();
  const tensor::Tensor reset = done->Reshape({x.dim(0), 1});
  return GruForward(weights_, x3, state, KeepFromReset(reset)).h;
}

}  // namespace ctxrl::nn
