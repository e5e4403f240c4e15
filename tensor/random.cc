#include "tensor/random.h"

namespace ctxrl::tensor {

template <typename T>
void FillUniform(const BasicTensor<T>& x, Rng& rng, double lo, double hi) {
  for (int64_t i = 0; i < x.size(); ++i) x.data()[i] = static_cast<T>(rng.Uniform(lo, hi));
}

template <typename T>
void FillNormal(const BasicTensor<T>& x, Rng& rng, double mean, double stddev) {
  for (int64_t i = 0; i < x.size(); ++i) {
    x.data()[i] = static_cast<T>(mean + stddev * rng.Normal());
  }
}

template <typename T>
void FillBernoulli(const BasicTensor<T>& x, Rng& rng, double p) {
  for (int64_t i = 0; i < x.size(); ++i) x.data()[i] = rng.Bernoulli(p) ? T(1) : T(0);
}

template <typename T>
BasicTensor<T> RandomUniform(const Shape& shape, Rng& rng, double lo, double hi) {
  BasicTensor<T> x = BasicTensor<T>::Empty(shape);
  FillUniform(x, rng, lo, hi);
  return x;
}

template <typename T>
BasicTensor<T> RandomNormal(const Shape& shape, Rng& rng, double mean, double stddev) {
  BasicTensor<T> x = BasicTensor<T>::Empty(shape);
  FillNormal(x, rng, mean, stddev);
  return x;
}

#define CTXRL_INSTANTIATE(T)                                                         \
  template void FillUniform<T>(const BasicTensor<T>&, Rng&, double, double);         \
  template void FillNormal<T>(const BasicTensor<T>&, Rng&, double, double);          \
  template void FillBernoulli<T>(const BasicTensor<T>&, Rng&, double);               \
  template BasicTensor<T> RandomUniform<T>(const Shape&, Rng&, double, double);      \
  template BasicTensor<T> RandomNormal<T>(const Shape&, Rng&, double, double);
CTXRL_INSTANTIATE(float)
CTXRL_INSTANTIATE(double)
#undef CTXRL_INSTANTIATE

}  // namespace ctxrl::tensor
