#include "rl/amago/masked_gru.h"

#include "autodiff/ops/activation.h"
#include "autodiff/ops/arithmetic.h"
#include "autodiff/ops/matmul.h"
#include "autodiff/ops/shape.h"
#include "base/check.h"
#include "nn/linear.h"
#include "nn/lstm.h"

namespace ctxrl::rl::amago {

template <typename T>
autodiff::BasicVar<T> MaskedGruForward(const std::vector<nn::GruLayerWeights<T>>& layers,
                                       const autodiff::BasicVar<T>& x,
                                       const autodiff::BasicVar<T>& keep) {
  using V = autodiff::BasicVar<T>;
  CTXRL_CHECK(!layers.empty()) << "MaskedGruForward with no layers";
  CTXRL_CHECK(x.rank() == 3 && x.dim(1) >= 1)
      << "GRU input must be [batch, time, features], got " << x.ShapeString();
  const int64_t batch = x.dim(0), time = x.dim(1);
  CTXRL_CHECK(keep.shape() == tensor::Shape({batch, time, 1}))
      << "GRU keep mask " << keep.ShapeString() << " for input " << x.ShapeString();
  // keep_t as [batch, 1], shared by the layers
  std::vector<V> keeps(static_cast<size_t>(time));
  for (int64_t t = 1; t < time; ++t) {
    keeps[static_cast<size_t>(t)] = autodiff::Reshape(autodiff::Slice(keep, 1, t, 1), {batch, 1});
  }
  V input = x;
  for (size_t l = 0; l < layers.size(); ++l) {
    const nn::GruLayerWeights<T>& w = layers[l];
    const int64_t hidden = w.w_hh.dim(1);
    CTXRL_CHECK(w.w_hh.rank() == 2 && w.w_hh.dim(0) == 3 * hidden && w.w_ih.rank() == 2 &&
                w.w_ih.dim(0) == 3 * hidden && w.w_ih.dim(1) == input.dim(2))
        << "GRU layer " << l << ": input " << input.ShapeString() << ", w_ih "
        << w.w_ih.ShapeString() << ", w_hh " << w.w_hh.ShapeString();
    // every step's input projection (with b_ih) in one GEMM: [batch, time, 3·hidden]
    const V projected = nn::LinearForward(input, w.w_ih, w.b_ih);
    std::vector<V> hs;
    hs.reserve(static_cast<size_t>(time));
    V h;
    for (int64_t t = 0; t < time; ++t) {
      const V xt = autodiff::Reshape(autodiff::Slice(projected, 1, t, 1), {batch, 3 * hidden});
      const std::vector<V> xg = autodiff::Split(xt, 1, {2 * hidden, hidden});
      V rz = xg[0], hn;
      if (t == 0) {
        // from a zero state the recurrent part is b_hh alone
        if (w.b_hh.defined()) {
          const std::vector<V> bs =
              autodiff::Split(autodiff::Reshape(w.b_hh, {1, 3 * hidden}), 1, {2 * hidden, hidden});
          rz = rz + bs[0];
          hn = bs[1];
        }
      } else {
        h = h * keeps[static_cast<size_t>(t)];
        V hg = autodiff::MatMul(h, w.w_hh, false, /*transpose_b=*/true);
        if (w.b_hh.defined()) hg = hg + w.b_hh;
        const std::vector<V> hgs = autodiff::Split(hg, 1, {2 * hidden, hidden});
        rz = rz + hgs[0];
        hn = hgs[1];
      }
      const std::vector<V> gates = autodiff::Split(autodiff::Sigmoid(rz), 1, {hidden, hidden});
      const V& r = gates[0];
      const V& z = gates[1];
      const V n = autodiff::Tanh(hn.defined() ? xg[1] + r * hn : xg[1]);
      // h' = (1 - z) n + z h = n + z (h - n); from zero: n - z n
      h = t == 0 ? n - z * n : n + z * (h - n);
      hs.push_back(h);
    }
    input = nn::StackSteps(hs);
  }
  return input;
}

template autodiff::BasicVar<float> MaskedGruForward(
    const std::vector<nn::GruLayerWeights<float>>&, const autodiff::BasicVar<float>&,
    const autodiff::BasicVar<float>&);
template autodiff::BasicVar<double> MaskedGruForward(
    const std::vector<nn::GruLayerWeights<double>>&, const autodiff::BasicVar<double>&,
    const autodiff::BasicVar<double>&);

}  // namespace ctxrl::rl::amago
