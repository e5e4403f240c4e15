#include "nn/internal/lstm_layer.h"

#include <algorithm>
#include <vector>

#include "Eigen/Core"
#include "autodiff/op.h"
#include "base/check.h"
#include "tensor/gemm.h"
#include "tensor/tensor.h"

namespace ctxrl::nn::internal {
namespace {

CTXRL_AUTODIFF_OP(kLstmLayer, "nn_lstm_layer");

using tensor::BasicTensor;

template <typename T>
using Rows = Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// step t of a time-major [time, batch, width] buffer, as a [batch, width] tensor view
template <typename T>
BasicTensor<T> Step(const BasicTensor<T>& x, int64_t t) {
  return x.Rows(t, 1).Reshape({x.dim(1), x.dim(2)});
}

// rows [r0, r0 + n) of step t
// The first row of `part`'s share of the batch. Shares start at multiples of 8 rows, where
// the whole batch's product starts a register tile too, so that the split products give the
// bits of the whole one (tensor/gemm.cc): the same numbers at any thread count.
int64_t ShareStart(int64_t batch, int part, int parts) {
  if (part == parts) return batch;
  return std::min(batch, (batch * part / parts + 4) / 8 * 8);
}

template <typename T>
BasicTensor<T> StepRows(const BasicTensor<T>& x, int64_t t, int64_t r0, int64_t n) {
  return Step(x, t).Rows(r0, n);
}

// steps [t0, t0 + count) of a time-major buffer as one [count·batch, width] matrix
template <typename T>
BasicTensor<T> Steps(const BasicTensor<T>& x, int64_t t0, int64_t count) {
  return x.Rows(t0, count).Reshape({count * x.dim(1), x.dim(2)});
}

// x = σ(x) as autodiff::Sigmoid computes it: (1 + tanh(x/2)) / 2
template <typename Block>
void SigmoidInPlace(Block x) {
  using T = typename Block::Scalar;
  x = T(0.5) * ((T(0.5) * x).tanh() + T(1));
}

// One step's nonlinear part for `rows` rows: a [rows, 4H] pre-activations in, activated gates
// out; c_prev [rows, H] or null (zero); c, tanh(c) and h [rows, H] out.
template <typename T>
void CellForward(T* a_data, const T* c_prev, T* c_data, T* tc_data, T* h_data, int64_t rows,
                 int64_t hidden) {
  auto a = Eigen::Map<Rows<T>>(a_data, rows, 4 * hidden);
  SigmoidInPlace(a.leftCols(2 * hidden));
  a.middleCols(2 * hidden, hidden) = a.middleCols(2 * hidden, hidden).tanh();
  SigmoidInPlace(a.rightCols(hidden));
  auto c = Eigen::Map<Rows<T>>(c_data, rows, hidden);
  c = a.leftCols(hidden) * a.middleCols(2 * hidden, hidden);
  if (c_prev != nullptr) {
    c += a.middleCols(hidden, hidden) * Eigen::Map<const Rows<T>>(c_prev, rows, hidden);
  }
  auto tc = Eigen::Map<Rows<T>>(tc_data, rows, hidden);
  tc = c.tanh();
  Eigen::Map<Rows<T>>(h_data, rows, hidden) = a.rightCols(hidden) * tc;
}

// Its backward for the same rows: a (activated), c_prev (or null), tanh(c), dh = dL/dh_t;
// dc holds dL/dc_t from later steps and leaves holding dL/dc_{t−1}; da [rows, 4H] out.
template <typename T>
void CellBackward(const T* a_data, const T* c_prev, const T* tc_data, const T* dh_data,
                  T* dc_data, T* da_data, int64_t rows, int64_t hidden) {
  const auto a = Eigen::Map<const Rows<T>>(a_data, rows, 4 * hidden);
  const auto i = a.leftCols(hidden), f = a.middleCols(hidden, hidden);
  const auto g = a.middleCols(2 * hidden, hidden), o = a.rightCols(hidden);
  const auto tc = Eigen::Map<const Rows<T>>(tc_data, rows, hidden);
  const auto dh = Eigen::Map<const Rows<T>>(dh_data, rows, hidden);
  auto dc = Eigen::Map<Rows<T>>(dc_data, rows, hidden);
  auto da = Eigen::Map<Rows<T>>(da_data, rows, 4 * hidden);
  // total dL/dc_t: from c_{t+1} (and the output) and through h_t = o·tanh(c_t)
  dc += dh * o * (T(1) - tc.square());
  da.leftCols(hidden) = dc * g * i * (T(1) - i);
  if (c_prev != nullptr) {
    da.middleCols(hidden, hidden) =
        dc * Eigen::Map<const Rows<T>>(c_prev, rows, hidden) * f * (T(1) - f);
  } else {
    da.middleCols(hidden, hidden).setZero();
  }
  da.middleCols(2 * hidden, hidden) = dc * i * (T(1) - g.square());
  da.rightCols(hidden) = dh * tc * o * (T(1) - o);
  dc *= f;
}

}  // namespace

template <typename T>
autodiff::BasicVar<T> LstmLayer(const autodiff::BasicVar<T>& projected,
                                const autodiff::BasicVar<T>& w_hh, const autodiff::BasicVar<T>& h0,
                                const autodiff::BasicVar<T>& c0) {
  CTXRL_CHECK(w_hh.rank() == 2 && w_hh.dim(0) == 4 * w_hh.dim(1) && projected.rank() == 3 &&
              projected.dim(0) >= 1 && projected.dim(2) == w_hh.dim(0))
      << "LstmLayer: projected " << projected.ShapeString() << " (time-major) for w_hh "
      << w_hh.ShapeString();
  const int64_t time = projected.dim(0), batch = projected.dim(1), hidden = w_hh.dim(1);
  const int64_t four = 4 * hidden;
  std::vector<autodiff::BasicVar<T>> inputs = {projected, w_hh};
  int h0_index = -1, c0_index = -1;
  for (const auto& [state, index] : {std::pair{&h0, &h0_index}, std::pair{&c0, &c0_index}}) {
    if (!state->defined()) continue;
    CTXRL_CHECK(state->rank() == 2 && state->dim(0) == batch && state->dim(1) == hidden)
        << "LstmLayer initial state " << state->ShapeString() << " for projected "
        << projected.ShapeString();
    *index = static_cast<int>(inputs.size());
    inputs.push_back(*state);
  }
  // forward values kept for backward; private to this op, rewritten by every (re)play
  const BasicTensor<T> gates = BasicTensor<T>::Empty({time, batch, four});  // activated
  const BasicTensor<T> cells = BasicTensor<T>::Empty({time, batch, hidden});
  const BasicTensor<T> tanh_cells = BasicTensor<T>::Empty({time, batch, hidden});
  // backward's dL/dh_t and dL/dc_t, carried back one step at a time
  const BasicTensor<T> dh_t = BasicTensor<T>::Empty({batch, hidden});
  const BasicTensor<T> dc_t = BasicTensor<T>::Empty({batch, hidden});
  return autodiff::MakeOp<T>(
      kLstmLayer, {time + 1, batch, hidden}, std::move(inputs),
      [time, batch, hidden, four, h0_index, c0_index, gates, cells, tanh_cells](
          const autodiff::OpInputs<T>& in, const BasicTensor<T>& out) {
        const BasicTensor<T>& w = in.value(1);
        const BasicTensor<T> h0v = h0_index >= 0 ? in.value(h0_index) : BasicTensor<T>();
        const BasicTensor<T> c0v = c0_index >= 0 ? in.value(c0_index) : BasicTensor<T>();
        // the batch's rows are independent through time: split them across the GEMM threads
        tensor::ParallelOnGemmThreads([&](int part, int parts) {
          const int64_t r0 = ShareStart(batch, part, parts),
                        n = ShareStart(batch, part + 1, parts) - r0;
          if (n == 0) return;
          for (int64_t t = 0; t < time; ++t) {
            const BasicTensor<T> a_t = StepRows(gates, t, r0, n);
            a_t.CopyFrom(StepRows(in.value(0), t, r0, n));
            if (t > 0) {
              tensor::Gemm(StepRows(out, t - 1, r0, n), false, w, true, T(1), T(1), a_t);
            } else if (h0_index >= 0) {
              tensor::Gemm(h0v.Rows(r0, n), false, w, true, T(1), T(1), a_t);
            }
            const T* c_prev = t > 0               ? StepRows(cells, t - 1, r0, n).data()
                              : c0_index >= 0 ? c0v.Rows(r0, n).data()
                                              : nullptr;
            CellForward(a_t.data(), c_prev, StepRows(cells, t, r0, n).data(),
                        StepRows(tanh_cells, t, r0, n).data(), StepRows(out, t, r0, n).data(), n,
                        hidden);
          }
        });
        Step(out, time).CopyFrom(Step(cells, time - 1));
      },
      [time, batch, hidden, four, h0_index, c0_index, gates, cells, tanh_cells, dh_t, dc_t](
          const autodiff::OpInputs<T>& in, const BasicTensor<T>& out, const BasicTensor<T>& gy,
          autodiff::GradSink<T>& sink) {
        const BasicTensor<T>& w = in.value(1);
        const bool need_p = sink.needs(0), need_w = sink.needs(1);
        const bool need_h0 = h0_index >= 0 && sink.needs(h0_index);
        const bool need_c0 = c0_index >= 0 && sink.needs(c0_index);
        // every step's gate gradients, time-major: written straight into the projection's
        // gradient when this is its first writer (each element exactly once)
        const typename autodiff::GradSink<T>::Target p_target =
            need_p ? sink.full_write(0)
                   : typename autodiff::GradSink<T>::Target{in.value(0), T(1)};
        const bool in_place = need_p && p_target.beta == T(0);
        const BasicTensor<T> da_all =
            in_place ? p_target.grad : BasicTensor<T>::Empty({time, batch, four});
        dh_t.CopyFrom(Step(gy, time - 1));
        dc_t.CopyFrom(Step(gy, time));
        BasicTensor<T> h0_grad;
        T h0_beta = T(1);
        if (need_h0) {
          const typename autodiff::GradSink<T>::Target target = sink.full_write(h0_index);
          h0_grad = target.grad;
          h0_beta = target.beta;
        }
        const BasicTensor<T> c0v = c0_index >= 0 ? in.value(c0_index) : BasicTensor<T>();
        tensor::ParallelOnGemmThreads([&](int part, int parts) {
          const int64_t r0 = ShareStart(batch, part, parts),
                        n = ShareStart(batch, part + 1, parts) - r0;
          if (n == 0) return;
          const BasicTensor<T> dh = dh_t.Rows(r0, n), dc = dc_t.Rows(r0, n);
          for (int64_t t = time - 1; t >= 0; --t) {
            const T* c_prev = t > 0               ? StepRows(cells, t - 1, r0, n).data()
                              : c0_index >= 0 ? c0v.Rows(r0, n).data()
                                              : nullptr;
            const BasicTensor<T> da = StepRows(da_all, t, r0, n);
            CellBackward(StepRows(gates, t, r0, n).data(), c_prev,
                         StepRows(tanh_cells, t, r0, n).data(), dh.data(), dc.data(), da.data(), n,
                         hidden);
            if (t > 0) {
              dh.CopyFrom(StepRows(gy, t - 1, r0, n));
              tensor::Gemm(da, false, w, false, T(1), T(1), dh);
            } else if (need_h0) {
              tensor::Gemm(da, false, w, false, T(1), h0_beta, h0_grad.Rows(r0, n));
            }
          }
        });
        if (need_c0) {
          const typename autodiff::GradSink<T>::Target target = sink.full_write(c0_index);
          if (target.beta == T(0)) {
            target.grad.CopyFrom(dc_t);
          } else {
            target.grad.array() += dc_t.array();
          }
        }
        if (need_w) {
          // dW_hh = Σ_t da_tᵀ·h_{t−1}: steps 1… against h_0…, one product over all of them
          const typename autodiff::GradSink<T>::Target target = sink.full_write(1);
          tensor::Gemm(Steps(da_all, 1, time - 1), true, Steps(out, 0, time - 1), false, T(1),
                       target.beta, target.grad);
          if (h0_index >= 0) {
            tensor::Gemm(Step(da_all, 0), true, in.value(h0_index), false, T(1), T(1),
                         target.grad);
          }
        }
        if (need_p && !in_place) p_target.grad.array() += da_all.array();
      });
}

#define CTXRL_NN_INSTANTIATE_LSTM_LAYER(T)                                                     \
  template autodiff::BasicVar<T> LstmLayer(const autodiff::BasicVar<T>&,                      \
                                           const autodiff::BasicVar<T>&,                      \
                                           const autodiff::BasicVar<T>&,                      \
                                           const autodiff::BasicVar<T>&);
CTXRL_NN_INSTANTIATE_LSTM_LAYER(float)
CTXRL_NN_INSTANTIATE_LSTM_LAYER(double)
#undef CTXRL_NN_INSTANTIATE_LSTM_LAYER

}  // namespace ctxrl::nn::internal
