#include "rl/amago/two_hot.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "Eigen/Core"
#include "autodiff/op.h"
#include "autodiff/ops/ops.h"
#include "base/check.h"

namespace ctxrl::rl::amago {

double Symlog(double x) { return std::copysign(std::log1p(std::fabs(x)), x); }

double Symexp(double y) { return std::copysign(std::expm1(std::fabs(y)), y); }

TwoHotBins::TwoHotBins(int num_bins, double min_return, double max_return) {
  CTXRL_CHECK(num_bins >= 2 && min_return < max_return)
      << "TwoHotBins(" << num_bins << ", " << min_return << ", " << max_return << ")";
  const double lo = Symlog(min_return), hi = Symlog(max_return);
  centres_.resize(static_cast<size_t>(num_bins));
  for (int i = 0; i < num_bins; ++i) {
    centres_[static_cast<size_t>(i)] = lo + (hi - lo) * i / (num_bins - 1);
  }
}

void TwoHotBins::Encode(double value, float* label) const {
  const int n = num_bins();
  const double y = Symlog(value);
  std::fill(label, label + n, 0.0f);
  // below: the last centre <= y; above: the first centre > y (both clamped to the bins)
  const auto first_above = std::upper_bound(centres_.begin(), centres_.end(), y);
  const int above = std::min(static_cast<int>(first_above - centres_.begin()), n - 1);
  const int below = std::max(static_cast<int>(first_above - centres_.begin()) - 1, 0);
  if (above == below) {
    label[below] = 1.0f;
    return;
  }
  const double to_below = std::fabs(y - centres_[static_cast<size_t>(below)]);
  const double to_above = std::fabs(centres_[static_cast<size_t>(above)] - y);
  const double w_below = to_above / (to_above + to_below);
  label[below] = static_cast<float>(w_below);
  label[above] = static_cast<float>(1.0 - w_below);
}

double TwoHotBins::Decode(const float* probs) const {
  double expectation = 0.0;
  for (int i = 0; i < num_bins(); ++i) expectation += probs[i] * centres_[static_cast<size_t>(i)];
  return Symexp(expectation);
}

namespace {

CTXRL_AUTODIFF_OP(kTwoHotCrossEntropy, "two_hot_cross_entropy");
CTXRL_AUTODIFF_OP(kTwoHotExpectation, "two_hot_expectation");

template <typename T>
using Array = Eigen::Array<T, Eigen::Dynamic, 1>;
template <typename T>
using Row = Eigen::Map<const Array<T>>;
template <typename T>
using MutableRow = Eigen::Map<Array<T>>;

// One row's safe probabilities, vectorised: s = softmax(z) and c = clip(s, 1e-6, 0.999) into
// s, c [n]; returns S = sum(c).
template <typename T>
T SafeRow(const T* z, Array<T>& s, Array<T>& c) {
  const Row<T> logits(z, s.size());
  s = (logits - logits.maxCoeff()).exp();
  s /= s.sum();
  c = s.max(T(1e-6)).min(T(0.999));
  return c.sum();
}

// dz += s (g - sum(g s)), with g zeroed where the clamp was active
template <typename T>
void SoftmaxBackward(const Array<T>& s, Array<T>& g, T* dz) {
  g = (s < T(1e-6) || s > T(0.999)).select(T(0), g);
  const T dot = (g * s).sum();
  MutableRow<T>(dz, s.size()) += s * (g - dot);
}

// Rows of bins of a [..., bins] tensor.
template <typename T>
int64_t Rows(const tensor::BasicTensor<T>& x) {
  return x.size() / x.dim(-1);
}

}  // namespace

template <typename T>
autodiff::BasicVar<T> TwoHotCrossEntropy(const autodiff::BasicVar<T>& logits,
                                         const autodiff::BasicVar<T>& labels) {
  const int64_t n = logits.dim(-1), rows = logits.value().size() / n;
  CTXRL_CHECK(labels.dim(-1) == n && labels.value().size() > 0 &&
              rows % (labels.value().size() / n) == 0)
      << "TwoHotCrossEntropy: labels " << labels.ShapeString() << " for logits "
      << logits.ShapeString();
  const int64_t label_rows = labels.value().size() / n;
  return autodiff::MakeOp<T>(
      kTwoHotCrossEntropy, logits.shape().WithDim(-1, 1), {logits, labels},
      [n, label_rows](const autodiff::OpInputs<T>& in, const tensor::BasicTensor<T>& out) {
        const tensor::BasicTensor<T>& z = in.value(0);
        const tensor::BasicTensor<T>& y = in.value(1);
        Array<T> s(n), c(n);
        for (int64_t r = 0; r < Rows(z); ++r) {
          const T total = SafeRow(z.data() + r * n, s, c);
          const Row<T> label(y.data() + (r % label_rows) * n, n);
          out[r] = -(label * c.log()).sum() + label.sum() * std::log(total);
        }
      },
      [n, label_rows](const autodiff::OpInputs<T>& in, const tensor::BasicTensor<T>&,
                      const tensor::BasicTensor<T>& gy, autodiff::GradSink<T>& sink) {
        if (!sink.needs(0)) return;
        const tensor::BasicTensor<T>& z = in.value(0);
        const tensor::BasicTensor<T>& y = in.value(1);
        const tensor::BasicTensor<T>& dz = sink.grad(0);
        Array<T> s(n), c(n), g(n);
        for (int64_t r = 0; r < Rows(z); ++r) {
          const T total = SafeRow(z.data() + r * n, s, c);
          const Row<T> label(y.data() + (r % label_rows) * n, n);
          g = gy[r] * (label.sum() / total - label / c);
          SoftmaxBackward(s, g, dz.data() + r * n);
        }
      });
}

template <typename T>
autodiff::BasicVar<T> TwoHotExpectation(const autodiff::BasicVar<T>& logits,
                                        const autodiff::BasicVar<T>& centres) {
  const int64_t n = logits.dim(-1);
  CTXRL_CHECK(centres.rank() == 1 && centres.dim(0) == n)
      << "TwoHotExpectation: centres " << centres.ShapeString() << " for logits "
      << logits.ShapeString();
  return autodiff::MakeOp<T>(
      kTwoHotExpectation, logits.shape().WithDim(-1, 1), {logits, centres},
      [n](const autodiff::OpInputs<T>& in, const tensor::BasicTensor<T>& out) {
        const tensor::BasicTensor<T>& z = in.value(0);
        const Row<T> b(in.value(1).data(), n);
        Array<T> s(n), c(n);
        for (int64_t r = 0; r < Rows(z); ++r) {
          const T total = SafeRow(z.data() + r * n, s, c);
          out[r] = (b * c).sum() / total;
        }
      },
      [n](const autodiff::OpInputs<T>& in, const tensor::BasicTensor<T>& out,
          const tensor::BasicTensor<T>& gy, autodiff::GradSink<T>& sink) {
        if (!sink.needs(0)) return;
        const tensor::BasicTensor<T>& z = in.value(0);
        const Row<T> b(in.value(1).data(), n);
        const tensor::BasicTensor<T>& dz = sink.grad(0);
        Array<T> s(n), c(n), g(n);
        for (int64_t r = 0; r < Rows(z); ++r) {
          const T total = SafeRow(z.data() + r * n, s, c);
          g = gy[r] * (b - out[r]) / total;
          SoftmaxBackward(s, g, dz.data() + r * n);
        }
      });
}

template <typename T>
autodiff::BasicVar<T> SymexpVar(const autodiff::BasicVar<T>& y) {
  return autodiff::Exp(autodiff::Relu(y)) - autodiff::Exp(autodiff::Relu(autodiff::Neg(y)));
}

#define CTXRL_INSTANTIATE(T)                                                               \
  template autodiff::BasicVar<T> TwoHotCrossEntropy(const autodiff::BasicVar<T>&,          \
                                                    const autodiff::BasicVar<T>&);         \
  template autodiff::BasicVar<T> TwoHotExpectation(const autodiff::BasicVar<T>&,           \
                                                   const autodiff::BasicVar<T>&);          \
  template autodiff::BasicVar<T> SymexpVar(const autodiff::BasicVar<T>&);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::rl::amago
