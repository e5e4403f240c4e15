#include "nn/window.h"

#include <utility>

#include "autodiff/ops/arithmetic.h"
#include "autodiff/ops/shape.h"
#include "base/check.h"

namespace ctxrl::nn {
namespace {

template <typename T>
void CheckTokens(const autodiff::BasicVar<T>& x, const char* what) {
  CTXRL_CHECK_EQ(x.rank(), 3) << what << " wants [batch, tokens, features], got "
                              << x.ShapeString();
}

}  // namespace

template <typename T>
tensor::BasicTensor<T> InputMaskTensor(int64_t batch, int64_t tokens,
                                       const std::vector<int64_t>& segments, double p, Rng& rng) {
  CTXRL_CHECK(p >= 0.0 && p <= 1.0) << "input mask probability " << p;
  int64_t features = 0;
  for (int64_t s : segments) {
    CTXRL_CHECK_GT(s, 0) << "input mask segment width";
    features += s;
  }
  tensor::BasicTensor<T> mask = tensor::BasicTensor<T>::Empty({batch, tokens, features});
  T* out = mask.data();
  for (int64_t i = 0; i < batch * tokens; ++i) {
    for (int64_t s : segments) {
      const T keep = rng.Bernoulli(p) ? T(0) : T(1);
      for (int64_t j = 0; j < s; ++j) *out++ = keep;
    }
  }
  return mask;
}

RandomInputMask::RandomInputMask(std::vector<int64_t> segments, double p)
    : segments_(std::move(segments)), features_(0), p_(p) {
  CTXRL_CHECK(p >= 0.0 && p <= 1.0) << "input mask probability " << p;
  CTXRL_CHECK(!segments_.empty()) << "RandomInputMask needs segments";
  for (int64_t s : segments_) {
    CTXRL_CHECK_GT(s, 0) << "input mask segment width";
    features_ += s;
  }
}

template <typename T>
autodiff::BasicVar<T> RandomInputMask::Forward(const autodiff::BasicVar<T>& x, bool training,
                                               Rng& rng) const {
  CheckTokens(x, "RandomInputMask");
  CTXRL_CHECK_EQ(x.dim(2), features_) << "RandomInputMask input " << x.ShapeString();
  if (!training || p_ == 0.0) return x;
  return x * autodiff::BasicVar<T>::Constant(
                 InputMaskTensor<T>(x.dim(0), x.dim(1), segments_, p_, rng));
}

int64_t SubsetSize(int64_t tokens, double fraction) {
  CTXRL_CHECK(tokens > 0 && fraction > 0.0 && fraction <= 1.0)
      << "SubsetSize(" << tokens << ", " << fraction << ")";
  const int64_t k = static_cast<int64_t>(fraction * static_cast<double>(tokens));
  return k < 1 ? 1 : k;
}

std::vector<int64_t> EvenlySpacedIndices(int64_t tokens, int64_t k) {
  CTXRL_CHECK(k >= 1 && k <= tokens) << "EvenlySpacedIndices(" << tokens << ", " << k << ")";
  std::vector<int64_t> out(static_cast<size_t>(k));
  if (k == 1) return out;  // numpy: linspace(0, K−1, 1) = [0]
  // numpy: step = (stop − start) / (num − 1), y = arange(num) · step, y[−1] = stop
  const double step = static_cast<double>(tokens - 1) / static_cast<double>(k - 1);
  for (int64_t i = 0; i < k; ++i) {
    out[static_cast<size_t>(i)] = static_cast<int64_t>(static_cast<double>(i) * step);
  }
  out.back() = tokens - 1;
  return out;
}

template <typename T>
autodiff::BasicVar<T> ShuffleTokens(const autodiff::BasicVar<T>& x, Rng& rng) {
  CheckTokens(x, "ShuffleTokens");
  const std::vector<int> perm = rng.Permutation(static_cast<int>(x.dim(1)));
  return autodiff::IndexSelect(x, 1, std::vector<int64_t>(perm.begin(), perm.end()));
}

template <typename T>
autodiff::BasicVar<T> RandomTokenSubset(const autodiff::BasicVar<T>& x, int64_t k, Rng& rng) {
  CheckTokens(x, "RandomTokenSubset");
  const int64_t batch = x.dim(0), tokens = x.dim(1), features = x.dim(2);
  CTXRL_CHECK(k >= 1 && k <= tokens) << "RandomTokenSubset k " << k << " of " << x.ShapeString();
  // per-sample indices: gather rows of the flattened [batch·tokens, features] view
  std::vector<int64_t> rows;
  rows.reserve(static_cast<size_t>(batch * k));
  for (int64_t b = 0; b < batch; ++b) {
    const std::vector<int> perm = rng.Permutation(static_cast<int>(tokens));
    for (int64_t i = 0; i < k; ++i) rows.push_back(b * tokens + perm[static_cast<size_t>(i)]);
  }
  const autodiff::BasicVar<T> flat = autodiff::Reshape(x, {batch * tokens, features});
  return autodiff::Reshape(autodiff::IndexSelect(flat, 0, std::move(rows)), {batch, k, features});
}

template <typename T>
autodiff::BasicVar<T> EvenlySpacedTokens(const autodiff::BasicVar<T>& x, int64_t k) {
  CheckTokens(x, "EvenlySpacedTokens");
  return autodiff::IndexSelect(x, 1, EvenlySpacedIndices(x.dim(1), k));
}

#define CTXRL_NN_INSTANTIATE_WINDOW(T)                                                           \
  template tensor::BasicTensor<T> InputMaskTensor<T>(int64_t, int64_t,                           \
                                                     const std::vector<int64_t>&, double, Rng&); \
  template autodiff::BasicVar<T> RandomInputMask::Forward(const autodiff::BasicVar<T>&, bool,    \
                                                          Rng&) const;                           \
  template autodiff::BasicVar<T> ShuffleTokens(const autodiff::BasicVar<T>&, Rng&);              \
  template autodiff::BasicVar<T> RandomTokenSubset(const autodiff::BasicVar<T>&, int64_t, Rng&); \
  template autodiff::BasicVar<T> EvenlySpacedTokens(const autodiff::BasicVar<T>&, int64_t);
CTXRL_NN_INSTANTIATE_WINDOW(float)
CTXRL_NN_INSTANTIATE_WINDOW(double)
#undef CTXRL_NN_INSTANTIATE_WINDOW

}  // namespace ctxrl::nn
