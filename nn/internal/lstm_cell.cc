#include "nn/internal/lstm_cell.h"

#include <vector>

#include "Eigen/Core"
#include "autodiff/op.h"
#include "base/check.h"
#include "tensor/tensor.h"

namespace ctxrl::nn::internal {
namespace {

CTXRL_AUTODIFF_OP(kLstmCell, "nn_lstm_cell");
CTXRL_AUTODIFF_OP(kLstmStatePart, "nn_lstm_state_part");

template <typename T>
using Rows = Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// a row-major [rows, cols] window of a buffer whose rows are `stride` apart
template <typename T>
using Strided = Eigen::Map<Rows<T>, 0, Eigen::OuterStride<>>;

template <typename T>
Strided<T> View(T* data, int64_t rows, int64_t cols, int64_t stride) {
  return Strided<T>(data, rows, cols, Eigen::OuterStride<>(stride));
}

// the activated gates of step t into `gates`, [batch, 4·hidden]: σ(a_i), σ(a_f), tanh(a_g),
// σ(a_o), with a = projected[:, t] + recurrent
template <typename T>
void Activate(const tensor::BasicTensor<T>& projected, int64_t t, const T* recurrent,
              const tensor::BasicTensor<T>& gates) {
  const int64_t batch = projected.dim(0), time = projected.dim(1), four = projected.dim(2);
  const int64_t hidden = four / 4;
  auto a = View<T>(gates.data(), batch, four, four);
  a = View<T>(projected.data() + t * four, batch, four, time * four);
  if (recurrent != nullptr) a += View<T>(const_cast<T*>(recurrent), batch, four, four);
  // σ(x) = (1 + tanh(x/2)) / 2, as autodiff::Sigmoid
  a.leftCols(2 * hidden) = T(0.5) * ((T(0.5) * a.leftCols(2 * hidden)).tanh() + T(1));
  a.middleCols(2 * hidden, hidden) = a.middleCols(2 * hidden, hidden).tanh();
  a.rightCols(hidden) = T(0.5) * ((T(0.5) * a.rightCols(hidden)).tanh() + T(1));
}

}  // namespace

template <typename T>
autodiff::BasicVar<T> LstmCell(const autodiff::BasicVar<T>& projected, int64_t t,
                               const autodiff::BasicVar<T>& recurrent,
                               const autodiff::BasicVar<T>& c_prev) {
  CTXRL_CHECK(projected.rank() == 3 && projected.dim(2) % 4 == 0 && t >= 0 && t < projected.dim(1))
      << "LstmCell step " << t << " of projected " << projected.ShapeString();
  const int64_t batch = projected.dim(0), hidden = projected.dim(2) / 4;
  std::vector<autodiff::BasicVar<T>> inputs = {projected};
  int rec = -1, prev = -1;
  if (recurrent.defined()) {
    CTXRL_CHECK(recurrent.rank() == 2 && recurrent.dim(0) == batch &&
                recurrent.dim(1) == 4 * hidden)
        << "LstmCell recurrent " << recurrent.ShapeString() << " for " << projected.ShapeString();
    rec = static_cast<int>(inputs.size());
    inputs.push_back(recurrent);
  }
  if (c_prev.defined()) {
    CTXRL_CHECK(c_prev.rank() == 2 && c_prev.dim(0) == batch && c_prev.dim(1) == hidden)
        << "LstmCell c_prev " << c_prev.ShapeString() << " for " << projected.ShapeString();
    prev = static_cast<int>(inputs.size());
    inputs.push_back(c_prev);
  }
  // the forward pass's activated gates, kept for the backward pass (which used to recompute
  // them: 11 % of an encoder update); private to this op, rewritten by every (re)play
  const tensor::BasicTensor<T> gates = tensor::BasicTensor<T>::Empty({batch, 4 * hidden});
  return autodiff::MakeOp<T>(
      kLstmCell, {2, batch, hidden}, std::move(inputs),
      [t, rec, prev, batch, hidden, gates](const autodiff::OpInputs<T>& in,
                                           const tensor::BasicTensor<T>& out) {
        Activate(in.value(0), t, rec >= 0 ? in.value(rec).data() : nullptr, gates);
        const auto a = View<T>(gates.data(), batch, 4 * hidden, 4 * hidden);
        auto h = View<T>(out.data(), batch, hidden, hidden);
        auto c = View<T>(out.data() + batch * hidden, batch, hidden, hidden);
        c = a.leftCols(hidden) * a.middleCols(2 * hidden, hidden);
        if (prev >= 0) {
          c += a.middleCols(hidden, hidden) * View<T>(in.value(prev).data(), batch, hidden, hidden);
        }
        h = a.rightCols(hidden) * c.tanh();
      },
      [t, rec, prev, batch, hidden, gates](const autodiff::OpInputs<T>& in,
                                           const tensor::BasicTensor<T>& out,
                                           const tensor::BasicTensor<T>& gy,
                                           autodiff::GradSink<T>& sink) {
        const tensor::BasicTensor<T>& proj = in.value(0);
        const auto a = View<T>(gates.data(), batch, 4 * hidden, 4 * hidden);
        const auto i = a.leftCols(hidden), f = a.middleCols(hidden, hidden);
        const auto g = a.middleCols(2 * hidden, hidden), o = a.rightCols(hidden);
        tensor::BasicTensor<T> scratch = tensor::BasicTensor<T>::Empty({batch, 6 * hidden});
        auto s6 = View<T>(scratch.data(), batch, 6 * hidden, 6 * hidden);
        auto tc = s6.leftCols(hidden);
        auto dc = s6.middleCols(hidden, hidden);
        auto da = s6.rightCols(4 * hidden);
        tc = View<T>(out.data() + batch * hidden, batch, hidden, hidden).tanh();
        const auto dh = View<T>(gy.data(), batch, hidden, hidden);
        const auto dc_out = View<T>(gy.data() + batch * hidden, batch, hidden, hidden);
        // total dL/dc: from c itself and through h = o·tanh(c)
        dc = dc_out + dh * o * (T(1) - tc.square());
        da.leftCols(hidden) = dc * g * i * (T(1) - i);
        if (prev >= 0) {
          const auto c0 = View<T>(in.value(prev).data(), batch, hidden, hidden);
          da.middleCols(hidden, hidden) = dc * c0 * f * (T(1) - f);
        } else {
          da.middleCols(hidden, hidden).setZero();
        }
        da.middleCols(2 * hidden, hidden) = dc * i * (T(1) - g.square());
        da.rightCols(hidden) = dh * tc * o * (T(1) - o);
        if (sink.needs(0)) {
          const int64_t time = proj.dim(1), four = 4 * hidden;
          View<T>(sink.grad(0).data() + t * four, batch, four, time * four) += da;
        }
        if (rec >= 0 && sink.needs(rec))
          View<T>(sink.grad(rec).data(), batch, 4 * hidden, 4 * hidden) += da;
        if (prev >= 0 && sink.needs(prev)) {
          View<T>(sink.grad(prev).data(), batch, hidden, hidden) += dc * f;
        }
      });
}

template <typename T>
autodiff::BasicVar<T> StatePart(const autodiff::BasicVar<T>& state, int index) {
  CTXRL_CHECK(state.rank() == 3 && state.dim(0) == 2 && (index == 0 || index == 1))
      << "StatePart " << index << " of " << state.ShapeString();
  const int64_t batch = state.dim(1), hidden = state.dim(2);
  return autodiff::MakeViewOp<T>(
      kLstmStatePart, state.value().Rows(index, 1).Reshape({batch, hidden}), state,
      [index, batch, hidden](const autodiff::OpInputs<T>&, const tensor::BasicTensor<T>&,
                             const tensor::BasicTensor<T>& gy, autodiff::GradSink<T>& sink) {
        if (sink.needs(0))
          sink.grad(0).Rows(index, 1).Reshape({batch, hidden}).array() += gy.array();
      });
}

#define CTXRL_NN_INSTANTIATE_LSTM_CELL(T)                                        \
  template autodiff::BasicVar<T> LstmCell(const autodiff::BasicVar<T>&, int64_t, \
                                          const autodiff::BasicVar<T>&,          \
                                          const autodiff::BasicVar<T>&);         \
  template autodiff::BasicVar<T> StatePart(const autodiff::BasicVar<T>&, int);
CTXRL_NN_INSTANTIATE_LSTM_CELL(float)
CTXRL_NN_INSTANTIATE_LSTM_CELL(double)
#undef CTXRL_NN_INSTANTIATE_LSTM_CELL

}  // namespace ctxrl::nn::internal
