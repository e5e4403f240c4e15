#include "rl/amago/input_norm.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/check.h"

namespace ctxrl::rl::amago {

InputNorm::InputNorm(int64_t dim, double beta) : dim_(dim), beta_(beta) {
  CTXRL_CHECK(dim >= 1 && beta > 0 && beta < 1) << "InputNorm(" << dim << ", " << beta << ")";
  mu_ = state_.Add("mu", tensor::Tensor::Zeros({dim}));
  nu_ = state_.Add("nu", tensor::Tensor::Full({dim}, 1.0f));
  t_ = state_.Add("t", tensor::Tensor::Full({1}, 1.0f));
}

void InputNorm::Update(const tensor::Tensor& x, const tensor::Tensor* row_mask) {
  CTXRL_CHECK(x.rank() >= 1 && x.dim(-1) == dim_)
      << "InputNorm(" << dim_ << ")::Update of " << x.ShapeString();
  const int64_t rows = x.size() / dim_;
  CTXRL_CHECK(row_mask == nullptr || row_mask->size() == rows)
      << "InputNorm mask " << row_mask->ShapeString() << " for " << rows << " rows";
  std::vector<double> sum(static_cast<size_t>(dim_), 0.0), square(static_cast<size_t>(dim_), 0.0);
  int64_t count = 0;
  for (int64_t r = 0; r < rows; ++r) {
    if (row_mask != nullptr && (*row_mask)[r] == 0.0f) continue;
    ++count;
    const float* row = x.data() + r * dim_;
    for (int64_t j = 0; j < dim_; ++j) {
      sum[static_cast<size_t>(j)] += row[j];
      square[static_cast<size_t>(j)] += double{row[j]} * row[j];
    }
  }
  if (count == 0) return;
  const double t = t_.value()[0] + 1.0;
  t_.value()[0] = static_cast<float>(t);
  const double beta_t = beta_ / (1.0 - std::pow(1.0 - beta_, t));
  for (int64_t j = 0; j < dim_; ++j) {
    const double mean = sum[static_cast<size_t>(j)] / count;
    const double mean_square = square[static_cast<size_t>(j)] / count;
    mu_.value()[j] = static_cast<float>((1.0 - beta_t) * mu_.value()[j] + beta_t * mean);
    nu_.value()[j] = static_cast<float>((1.0 - beta_t) * nu_.value()[j] + beta_t * mean_square);
  }
}

tensor::Tensor InputNorm::Normalize(const tensor::Tensor& x) const {
  CTXRL_CHECK(x.rank() >= 1 && x.dim(-1) == dim_)
      << "InputNorm(" << dim_ << ")::Normalize of " << x.ShapeString();
  std::vector<float> mu(static_cast<size_t>(dim_)), sigma(static_cast<size_t>(dim_));
  for (int64_t j = 0; j < dim_; ++j) {
    const float m = mu_.value()[j];
    float s = std::sqrt(nu_.value()[j] - m * m + 1e-5f);
    s = std::isnan(s) ? 1e-3f : std::clamp(s, 1e-3f, 1e6f);
    mu[static_cast<size_t>(j)] = m;
    sigma[static_cast<size_t>(j)] = s;
  }
  tensor::Tensor out = tensor::Tensor::Empty(x.shape());
  const int64_t rows = x.size() / dim_;
  for (int64_t r = 0; r < rows; ++r) {
    for (int64_t j = 0; j < dim_; ++j) {
      const size_t k = static_cast<size_t>(j);
      const float centred = x[r * dim_ + j] - mu[k];
      out[r * dim_ + j] = sigma[k] > 0.01f ? std::clamp(centred / sigma[k], -1e4f, 1e4f) : centred;
    }
  }
  return out;
}

}  // namespace ctxrl::rl::amago
