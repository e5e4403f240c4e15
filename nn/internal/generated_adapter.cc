#include "nn/internal/generated_adapter.h"

#include <cstring>
#include <vector>

#include "Eigen/Core"
#include "autodiff/op.h"
#include "base/check.h"
#include "tensor/gemm.h"
#include "tensor/tensor.h"

namespace ctxrl::nn::internal {
namespace {

CTXRL_AUTODIFF_OP(kGeneratedAdapter, "nn_generated_adapter");

using tensor::BasicTensor;

template <typename T>
using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;

// Sizes (batch, features f, bottleneck k, hidden m) and the first row of each generated
// tensor in the output layer.
struct Layout {
  int64_t batch, f, k, m;
  int64_t b1() const { return k * f; }
  int64_t w2() const { return k * f + k; }
  int64_t b2() const { return 2 * k * f + k; }
  int64_t rows() const { return 2 * k * f + k + f; }
};

// p[i, o, :] = w1[o, i, :]: W1's rows (o, i) regrouped by input feature, so that one product
// h·p gives every W1_j·h at once
template <typename T>
void GroupByFeature(const T* w1, const Layout& l, T* p) {
  for (int64_t o = 0; o < l.k; ++o) {
    for (int64_t i = 0; i < l.f; ++i) {
      std::memcpy(p + (i * l.k + o) * l.m, w1 + (o * l.f + i) * l.m,
                  static_cast<size_t>(l.m) * sizeof(T));
    }
  }
}

// The inverse, into W1's gradient rows: g[o, i, :] = beta·g[o, i, :] + dp[i, o, :]
// (beta 0 stores, ignoring g's contents).
template <typename T>
void UngroupInto(const T* dp, const Layout& l, T beta, T* g) {
  for (int64_t o = 0; o < l.k; ++o) {
    for (int64_t i = 0; i < l.f; ++i) {
      Eigen::Map<Vector<T>> out(g + (o * l.f + i) * l.m, l.m);
      const Eigen::Map<const Vector<T>> in(dp + (i * l.k + o) * l.m, l.m);
      if (beta == T(0)) {
        out = in;
      } else {
        out += in;
      }
    }
  }
}

// y[b, :] += x[b]·u[b, :] with x[b] the [k, m] matrix of sample b
template <typename T>
void AddContractHidden(const T* x, const T* u, const Layout& l, T* y) {
  for (int64_t b = 0; b < l.batch; ++b) {
    Eigen::Map<Vector<T>>(y + b * l.k, l.k).noalias() +=
        Eigen::Map<const Matrix<T>>(x + b * l.k * l.m, l.k, l.m) *
        Eigen::Map<const Vector<T>>(u + b * l.m, l.m);
  }
}

// y[b, :] += x[b]ᵀ·v[b, :]
template <typename T>
void AddContractBottleneck(const T* x, const T* v, const Layout& l, T* y) {
  for (int64_t b = 0; b < l.batch; ++b) {
    Eigen::Map<Vector<T>>(y + b * l.m, l.m).noalias() +=
        Eigen::Map<const Matrix<T>>(x + b * l.k * l.m, l.k, l.m).transpose() *
        Eigen::Map<const Vector<T>>(v + b * l.k, l.k);
  }
}

// x[b] = v[b, :] ⊗ u[b, :], [k, m] per sample
template <typename T>
void Outer(const T* v, const T* u, const Layout& l, T* x) {
  for (int64_t b = 0; b < l.batch; ++b) {
    Eigen::Map<Matrix<T>>(x + b * l.k * l.m, l.k, l.m).noalias() =
        Eigen::Map<const Vector<T>>(v + b * l.k, l.k) *
        Eigen::Map<const Vector<T>>(u + b * l.m, l.m).transpose();
  }
}

// y[b, :] += row (a broadcast bias)
template <typename T>
void AddRow(const BasicTensor<T>& row, const BasicTensor<T>& y) {
  Eigen::Map<Matrix<T>>(y.data(), y.dim(0), y.dim(1)).rowwise() +=
      Eigen::Map<const Vector<T>>(row.data(), row.size()).transpose();
}

// g = beta·g + Σ_b x[b, :] (beta 0 stores)
template <typename T>
void ColumnSumInto(const BasicTensor<T>& x, T beta, const BasicTensor<T>& g) {
  Eigen::Map<Vector<T>> out(g.data(), g.size());
  const auto sum = Eigen::Map<const Matrix<T>>(x.data(), x.dim(0), x.dim(1)).colwise().sum();
  if (beta == T(0)) {
    out = sum.transpose();
  } else {
    out += sum.transpose();
  }
}

// The output layer's row blocks as the matrices the products need.
template <typename T>
struct Blocks {
  Blocks(const BasicTensor<T>& w, const Layout& l)
      : w1(w.Rows(0, l.k * l.f)),
        wb1(w.Rows(l.b1(), l.k)),
        w2(w.Rows(l.w2(), l.f * l.k).Reshape({l.f, l.k * l.m})),
        wb2(w.Rows(l.b2(), l.f)) {}
  BasicTensor<T> w1;   // [k·f, m], rows (o, i)
  BasicTensor<T> wb1;  // [k, m]
  BasicTensor<T> w2;   // [f, k·m], row i holds (o, j)
  BasicTensor<T> wb2;  // [f, m]
};

// The bias's blocks: c1 [k, f], cb1 [k], c2 [f, k], cb2 [f].
template <typename T>
struct BiasBlocks {
  BiasBlocks(const BasicTensor<T>& c, const Layout& l)
      : c1(c.Rows(0, l.k * l.f).Reshape({l.k, l.f})),
        cb1(c.Rows(l.b1(), l.k)),
        c2(c.Rows(l.w2(), l.f * l.k).Reshape({l.f, l.k})),
        cb2(c.Rows(l.b2(), l.f)) {}
  BasicTensor<T> c1, cb1, c2, cb2;
};

}  // namespace

template <typename T>
autodiff::BasicVar<T> GeneratedAdapter(const autodiff::BasicVar<T>& h,
                                       const autodiff::BasicVar<T>& hidden,
                                       const autodiff::BasicVar<T>& weight,
                                       const autodiff::BasicVar<T>& bias, int64_t bottleneck,
                                       const autodiff::BasicVar<T>& formed_w2t,
                                       const autodiff::BasicVar<T>& formed_b2) {
  CTXRL_CHECK(h.rank() == 2 && hidden.rank() == 2 && hidden.dim(0) == h.dim(0) && bottleneck > 0)
      << "generated adapter: input " << h.ShapeString() << ", hypernetwork hidden "
      << hidden.ShapeString() << ", bottleneck " << bottleneck;
  const Layout l{h.dim(0), h.dim(1), bottleneck, hidden.dim(1)};
  CTXRL_CHECK(weight.rank() == 2 && weight.dim(0) == l.rows() && weight.dim(1) == l.m)
      << "generated adapter: output layer " << weight.ShapeString() << " for input "
      << h.ShapeString() << ", bottleneck " << bottleneck << " and hidden "
      << hidden.ShapeString() << " (needs [" << l.rows() << ", " << l.m << "])";
  const bool has_bias = bias.defined();
  CTXRL_CHECK(!has_bias || (bias.rank() == 1 && bias.dim(0) == l.rows()))
      << "generated adapter: output bias " << bias.ShapeString() << " for " << l.rows()
      << " generated numbers";
  const bool formed = formed_w2t.defined();
  CTXRL_CHECK(formed == formed_b2.defined() &&
              (!formed || (formed_w2t.shape() == tensor::Shape({l.batch, l.k, l.f}) &&
                           formed_b2.shape() == tensor::Shape({l.batch, l.f}) &&
                           !formed_w2t.requires_grad() && !formed_b2.requires_grad())))
      << "generated adapter: formed W2ᵀ " << formed_w2t.ShapeString() << " and b2 "
      << formed_b2.ShapeString() << " for input " << h.ShapeString() << " and bottleneck "
      << bottleneck << " (need both or neither, constants [" << l.batch << ", " << l.k << ", "
      << l.f << "] and [" << l.batch << ", " << l.f << "])";
  std::vector<autodiff::BasicVar<T>> inputs = {h, hidden, weight};
  if (has_bias) inputs.push_back(bias);
  // the formed tensors come last, at formed_at and formed_at + 1
  const size_t formed_at = inputs.size();
  if (formed) {
    inputs.push_back(formed_w2t);
    inputs.push_back(formed_b2);
  }
  // forward intermediates kept for backward; private to this op, rewritten by every (re)play
  const BasicTensor<T> p = BasicTensor<T>::Empty({l.f, l.k * l.m});      // W1 by feature
  const BasicTensor<T> t = BasicTensor<T>::Empty({l.batch, l.k * l.m});  // h·p
  const BasicTensor<T> x = BasicTensor<T>::Empty({l.batch, l.k * l.m});  // r ⊗ u
  const BasicTensor<T> r = BasicTensor<T>::Empty({l.batch, l.k});        // ReLU(W1·h + b1)
  // backward's scratch, kept with the op so that a (compiled) step allocates nothing
  const BasicTensor<T> dx = BasicTensor<T>::Empty({l.batch, l.k * l.m});  // d(r ⊗ u), d(h·p)
  const BasicTensor<T> dr = BasicTensor<T>::Empty({l.batch, l.k});
  const BasicTensor<T> dp = BasicTensor<T>::Empty({l.f, l.k * l.m});
  return autodiff::MakeOp<T>(
      kGeneratedAdapter, {l.batch, l.f}, std::move(inputs),
      [l, has_bias, formed, formed_at, p, t, x, r](const autodiff::OpInputs<T>& in,
                                                   const BasicTensor<T>& y) {
        const BasicTensor<T>& hv = in.value(0);
        const BasicTensor<T>& u = in.value(1);
        const Blocks<T> w(in.value(2), l);
        // r = ReLU(Σ_j u_j·(W1_j·h) + b1), with b1 = u·Wb1ᵀ (+ the bias's share)
        GroupByFeature(w.w1.data(), l, p.data());
        tensor::Gemm(hv, false, p, false, T(1), T(0), t);
        tensor::Gemm(u, false, w.wb1, true, T(1), T(0), r);
        if (has_bias) {
          const BiasBlocks<T> c(in.value(3), l);
          tensor::Gemm(hv, false, c.c1, true, T(1), T(1), r);
          AddRow(c.cb1, r);
        }
        AddContractHidden(t.data(), u.data(), l, r.data());
        r.array() = r.array().max(T(0));
        // x = r ⊗ u, which the backward needs
        Outer(r.data(), u.data(), l, x.data());
        if (formed) {  // y = W2_b·r_b + b2_b per sample, with the formed weights
          const BasicTensor<T>& b2 = in.value(formed_at + 1);
          std::memcpy(y.data(), b2.data(), static_cast<size_t>(y.size()) * sizeof(T));
          tensor::BatchedGemm(r.Reshape({l.batch, 1, l.k}), false, in.value(formed_at), false,
                              T(1), T(1), y.Reshape({l.batch, 1, l.f}));
          return;
        }
        // y = (r ⊗ u)·W2ᵀ + b2, with b2 = u·Wb2ᵀ (+ the bias's share)
        tensor::Gemm(x, false, w.w2, true, T(1), T(0), y);
        tensor::Gemm(u, false, w.wb2, true, T(1), T(1), y);
        if (has_bias) {
          const BiasBlocks<T> c(in.value(3), l);
          tensor::Gemm(r, false, c.c2, true, T(1), T(1), y);
          AddRow(c.cb2, y);
        }
      },
      [l, has_bias, p, t, x, r, dx, dr, dp](const autodiff::OpInputs<T>& in,
                                            const BasicTensor<T>&, const BasicTensor<T>& gy,
                                            autodiff::GradSink<T>& sink) {
        const BasicTensor<T>& hv = in.value(0);
        const BasicTensor<T>& u = in.value(1);
        const Blocks<T> w(in.value(2), l);
        const bool need_h = sink.needs(0), need_u = sink.needs(1), need_w = sink.needs(2);
        const bool need_c = has_bias && sink.needs(3);
        // each input's gradient blocks are written once each and together cover it, so the
        // first write of every block takes the same beta
        const T beta_w = need_w ? sink.full_write(2).beta : T(1);
        const T beta_c = need_c ? sink.full_write(3).beta : T(1);
        const Blocks<T> gw(need_w ? sink.grad(2) : in.value(2), l);
        // the W2 / b2 half
        if (need_w) {
          tensor::Gemm(gy, true, x, false, T(1), beta_w, gw.w2);
          tensor::Gemm(gy, true, u, false, T(1), beta_w, gw.wb2);
        }
        if (need_c) {
          const BiasBlocks<T> gc(sink.grad(3), l);
          tensor::Gemm(gy, true, r, false, T(1), beta_c, gc.c2);
          ColumnSumInto(gy, beta_c, gc.cb2);
        }
        tensor::Gemm(gy, false, w.w2, false, T(1), T(0), dx);
        if (has_bias) {
          tensor::Gemm(gy, false, BiasBlocks<T>(in.value(3), l).c2, false, T(1), T(0), dr);
        } else {
          dr.SetZero();
        }
        AddContractHidden(dx.data(), u.data(), l, dr.data());
        BasicTensor<T> gu;
        if (need_u) {
          const typename autodiff::GradSink<T>::Target target = sink.full_write(1);
          gu = target.grad;
          tensor::Gemm(gy, false, w.wb2, false, T(1), target.beta, gu);
          AddContractBottleneck(dx.data(), r.data(), l, gu.data());
        }
        // through the ReLU, then the W1 / b1 half; dx now holds d(h·p) = dpre ⊗ u
        dr.array() = (r.array() > T(0)).select(dr.array(), T(0));
        Outer(dr.data(), u.data(), l, dx.data());
        if (need_w) {
          tensor::Gemm(hv, true, dx, false, T(1), T(0), dp);
          UngroupInto(dp.data(), l, beta_w, gw.w1.data());
          tensor::Gemm(dr, true, u, false, T(1), beta_w, gw.wb1);
        }
        if (need_c) {
          const BiasBlocks<T> gc(sink.grad(3), l);
          tensor::Gemm(dr, true, hv, false, T(1), beta_c, gc.c1);
          ColumnSumInto(dr, beta_c, gc.cb1);
        }
        if (need_h) {
          const typename autodiff::GradSink<T>::Target target = sink.full_write(0);
          tensor::Gemm(dx, false, p, true, T(1), target.beta, target.grad);
          if (has_bias) {
            tensor::Gemm(dr, false, BiasBlocks<T>(in.value(3), l).c1, false, T(1), T(1),
                         target.grad);
          }
        }
        if (need_u) {
          tensor::Gemm(dr, false, w.wb1, false, T(1), T(1), gu);
          AddContractBottleneck(t.data(), dr.data(), l, gu.data());
        }
      });
}

#define CTXRL_NN_INSTANTIATE_GENERATED_ADAPTER(T)                                              \
  template autodiff::BasicVar<T> GeneratedAdapter(                                             \
      const autodiff::BasicVar<T>&, const autodiff::BasicVar<T>&, const autodiff::BasicVar<T>&, \
      const autodiff::BasicVar<T>&, int64_t, const autodiff::BasicVar<T>&,                      \
      const autodiff::BasicVar<T>&);
CTXRL_NN_INSTANTIATE_GENERATED_ADAPTER(float)
CTXRL_NN_INSTANTIATE_GENERATED_ADAPTER(double)
#undef CTXRL_NN_INSTANTIATE_GENERATED_ADAPTER

}  // namespace ctxrl::nn::internal
