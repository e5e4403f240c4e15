#include "rl/amago/exploration.h"

#include <algorithm>

#include "base/check.h"

namespace ctxrl::rl::amago {

EpsilonGreedy::EpsilonGreedy(const AmagoConfig& config, Rng rng)
    : start_(config.eps_start()),
      end_(config.eps_end()),
      anneal_steps_(config.eps_anneal_steps()),
      randomize_(config.randomize_eps()),
      rng_(rng) {}

double EpsilonGreedy::Ceiling(int64_t step) const {
  const double progress = static_cast<double>(step) / static_cast<double>(anneal_steps_);
  return std::max(start_ - (start_ - end_) * progress, end_);
}

void EpsilonGreedy::Apply(const std::vector<char>& starts, tensor::Tensor& actions) {
  CTXRL_CHECK(actions.rank() == 2 && static_cast<int64_t>(starts.size()) == actions.dim(0))
      << "EpsilonGreedy: actions " << actions.ShapeString() << " for " << starts.size()
      << " instances";
  const int64_t n = actions.dim(0), a = actions.dim(1);
  const bool fresh = static_cast<int64_t>(multipliers_.size()) != n;
  multipliers_.resize(static_cast<size_t>(n), 1.0);
  for (int64_t i = 0; i < n; ++i) {
    if (fresh || starts[static_cast<size_t>(i)]) {
      multipliers_[static_cast<size_t>(i)] = randomize_ ? rng_.UniformDouble() : 1.0;
    }
  }
  const double ceiling = Ceiling(step_);
  for (int64_t i = 0; i < n; ++i) {
    const double eps = multipliers_[static_cast<size_t>(i)] * ceiling;
    for (int64_t j = 0; j < a; ++j) {
      const double noisy = actions[i * a + j] + eps * rng_.Normal();
      actions[i * a + j] = static_cast<float>(std::clamp(noisy, -1.0, 1.0));
    }
  }
  ++step_;
}

}  // namespace ctxrl::rl::amago
