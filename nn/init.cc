#include "nn/init.h"

#include <cmath>

#include "base/check.h"
#include "tensor/random.h"

namespace ctxrl::nn {

tensor::Tensor UniformFanIn(const tensor::Shape& shape, int64_t fan_in, Rng& rng) {
  CTXRL_CHECK_GT(fan_in, 0) << "UniformFanIn for shape " << shape.ToString();
  const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
  return tensor::RandomUniform<float>(shape, rng, -bound, bound);
}

}  // namespace ctxrl::nn
