#include "contextual/explicit_context.h"

#include <algorithm>
#include <utility>

#include "base/check.h"

namespace ctxrl::contextual {

void ExplicitContext::TrainingRange(const envs::ContextRange& range, double* lo, double* hi) {
  if (range.listed_values.empty()) {
    *lo = range.train_min;
    *hi = range.train_max;
    return;
  }
  const auto [min, max] =
      std::minmax_element(range.listed_values.begin(), range.listed_values.end());
  *lo = *min;
  *hi = *max;
}

ExplicitContext::ExplicitContext(std::vector<envs::ContextRange> ranges, ContextScaling scaling)
    : ranges_(std::move(ranges)), scaling_(scaling) {
  CTXRL_CHECK(!ranges_.empty()) << "an explicit context of no parameters";
  CTXRL_CHECK(scaling_ == CONTEXT_SCALING_MIN_MAX || scaling_ == CONTEXT_SCALING_RAW)
      << "context scaling " << ContextScaling_Name(scaling_);
  for (const envs::ContextRange& range : ranges_) {
    double lo = 0, hi = 0;
    TrainingRange(range, &lo, &hi);
    if (scaling_ == CONTEXT_SCALING_RAW || !(hi > lo)) {
      scale_.push_back(1.0f);
      offset_.push_back(0.0f);
    } else {
      // c' = 2 (c - lo) / (hi - lo) - 1
      scale_.push_back(static_cast<float>(2.0 / (hi - lo)));
      offset_.push_back(static_cast<float>(-2.0 * lo / (hi - lo) - 1.0));
    }
  }
}

tensor::Tensor ExplicitContext::Scale(const tensor::Tensor& contexts) const {
  const int64_t c = dim();
  CTXRL_CHECK(contexts.defined() && contexts.rank() == 2 && contexts.dim(1) == c)
      << "explicit contexts " << (contexts.defined() ? contexts.ShapeString() : "undefined")
      << " for " << c << " parameters";
  tensor::Tensor scaled = tensor::Tensor::Empty(contexts.shape());
  for (int64_t i = 0; i < contexts.size(); ++i) {
    scaled[i] = contexts[i] * scale_[i % c] + offset_[i % c];
  }
  return scaled;
}

tensor::Tensor SharedRowBlocks(const tensor::Tensor& rows) {
  CTXRL_CHECK_EQ(rows.rank(), 2) << "SharedRowBlocks of " << rows.ShapeString();
  const int64_t b = rows.dim(0), c = rows.dim(1);
  const auto same = [&](int64_t i, int64_t j) {
    for (int64_t k = 0; k < c; ++k) {
      if (rows[i * c + k] != rows[j * c + k]) return false;
    }
    return true;
  };
  // the block length is the first run's, if every block of that length is uniform
  int64_t r = 1;
  while (r < b && same(0, r)) ++r;
  bool blocks = b % r == 0;
  for (int64_t i = 0; blocks && i < b; ++i) blocks = same(i - i % r, i);
  if (!blocks || r == 1) return rows;
  tensor::Tensor shared = tensor::Tensor::Empty({b / r, c});
  for (int64_t g = 0; g < b / r; ++g) {
    for (int64_t k = 0; k < c; ++k) shared[g * c + k] = rows[g * r * c + k];
  }
  return shared;
}

}  // namespace ctxrl::contextual
