#include "rl/amago/popart.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/check.h"

namespace ctxrl::rl::amago {

PopArt::PopArt(int num_gammas, double beta, double init_nu) : g_(num_gammas), beta_(beta) {
  CTXRL_CHECK(num_gammas >= 1 && beta > 0 && beta < 1 && init_nu > 0)
      << "PopArt(" << num_gammas << ", " << beta << ", " << init_nu << ")";
  mu_ = state_.Add("mu", tensor::Tensor::Zeros({g_, 1}));
  nu_ = state_.Add("nu", tensor::Tensor::Full({g_, 1}, static_cast<float>(init_nu)));
  w_ = state_.Add("w", tensor::Tensor::Full({g_, 1}, 1.0f));
  b_ = state_.Add("b", tensor::Tensor::Zeros({g_, 1}));
  t_ = state_.Add("t", tensor::Tensor::Full({g_, 1}, 1.0f));
}

double PopArt::sigma(int g) const {
  const double m = mu_.value()[g];
  const double inner = std::clamp(double{nu_.value()[g]} - m * m, 1e-4, 1e8);
  return std::clamp(std::sqrt(inner), 1e-4, 1e6);
}

void PopArt::Update(const tensor::Tensor& values, const tensor::Tensor* row_mask) {
  CTXRL_CHECK(values.rank() == 2 && values.dim(1) == g_)
      << "PopArt(" << g_ << ")::Update of " << values.ShapeString();
  const int64_t rows = values.dim(0);
  CTXRL_CHECK(row_mask == nullptr || row_mask->size() == rows)
      << "PopArt mask " << row_mask->ShapeString() << " for " << rows << " rows";
  std::vector<double> sum(static_cast<size_t>(g_), 0.0), square(static_cast<size_t>(g_), 0.0);
  int64_t count = 0;
  for (int64_t r = 0; r < rows; ++r) {
    if (row_mask != nullptr && (*row_mask)[r] == 0.0f) continue;
    ++count;
    for (int g = 0; g < g_; ++g) {
      const double y = values[r * g_ + g];
      sum[static_cast<size_t>(g)] += y;
      square[static_cast<size_t>(g)] += y * y;
    }
  }
  if (count == 0) return;
  for (int g = 0; g < g_; ++g) {
    const double old_sigma = sigma(g), old_mu = mu(g);
    const double t = t_.value()[g] + 1.0;
    t_.value()[g] = static_cast<float>(t);
    const double beta_t = beta_ / (1.0 - std::pow(1.0 - beta_, t));
    mu_.value()[g] =
        static_cast<float>((1.0 - beta_t) * old_mu + beta_t * sum[static_cast<size_t>(g)] / count);
    nu_.value()[g] = static_cast<float>((1.0 - beta_t) * nu_.value()[g] +
                                        beta_t * square[static_cast<size_t>(g)] / count);
    // rescale the affine part so that sigma (w q + b) + mu keeps its value for every q
    const double new_sigma = sigma(g);
    w_.value()[g] = static_cast<float>(w_.value()[g] * old_sigma / new_sigma);
    b_.value()[g] = static_cast<float>((old_sigma * b_.value()[g] + old_mu - mu(g)) / new_sigma);
  }
}

}  // namespace ctxrl::rl::amago
