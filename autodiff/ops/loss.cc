#include "autodiff/ops/loss.h"

#include "autodiff/ops/arithmetic.h"
#include "autodiff/ops/math.h"
#include "autodiff/ops/reduce.h"

namespace ctxrl::autodiff {

template <typename T>
BasicVar<T> Mse(const BasicVar<T>& prediction, const BasicVar<T>& target) {
  return Mean(Square(Sub(prediction, target)));
}

template BasicVar<float> Mse<float>(const BasicVar<float>&, const BasicVar<float>&);
template BasicVar<double> Mse<double>(const BasicVar<double>&, const BasicVar<double>&);

}  // namespace ctxrl::autodiff
