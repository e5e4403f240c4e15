#include "rl/tanh_gaussian.h"

#include <cmath>
#include <cstdint>
#include <vector>

#include "autodiff/var.h"
#include "gtest/gtest.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {
namespace {

using autodiff::Var;
using tensor::Tensor;

TEST(TanhGaussianTest, SquashLogStdMapsOntoTheConfiguredRange) {
  const Var raw = Var::Constant(Tensor::FromVector({3}, std::vector<float>{-100, 0, 100}));
  EXPECT_EQ(SquashLogStd(raw, -5, 2).value().ToVector(), (std::vector<float>{-5, -1.5, 2}));
}

// Evaluates log pi(a) of a 1-D squashed Gaussian on a grid of actions by inverting the squash.
std::vector<double> LogDensityOnGrid(double mean, double log_std, float scale, float bias,
                                     const std::vector<double>& actions) {
  const int64_t n = static_cast<int64_t>(actions.size());
  Tensor noise = Tensor::Empty({n, 1});
  for (int64_t i = 0; i < n; ++i) {
    const double u = std::atanh((actions[i] - bias) / scale);
    noise[i] = static_cast<float>((u - mean) / std::exp(log_std));
  }
  const SquashedGaussianSample s = SampleSquashedGaussian(
      Var::Constant(Tensor::Full({n, 1}, float(mean))),
      Var::Constant(Tensor::Full({n, 1}, float(log_std))), Var::Constant(noise), {scale}, {bias});
  std::vector<double> out(n);
  for (int64_t i = 0; i < n; ++i) {
    EXPECT_NEAR(s.action.value()[i], actions[i], 1e-4 * scale);
    out[i] = s.log_prob.value()[i];
  }
  return out;
}

TEST(TanhGaussianTest, SquashedGaussianDensityIntegratesToOneAndMatchesChangeOfVariables) {
  struct Case {
    double mean, log_std;
    float scale, bias;
  };
  for (const Case& c : {Case{0.3, -0.5, 1, 0}, Case{-1.0, -1.5, 1, 0}, Case{0.5, 0.0, 2, 0.5}}) {
    const int n = 40001;
    std::vector<double> actions(n);
    const double lo = c.bias - c.scale, width = 2.0 * c.scale;
    for (int i = 0; i < n; ++i) actions[i] = lo + width * (i + 0.5) / n;  // midpoints
    const std::vector<double> log_pi =
        LogDensityOnGrid(c.mean, c.log_std, c.scale, c.bias, actions);
    double integral = 0;
    for (int i = 0; i < n; ++i) integral += std::exp(log_pi[i]) * width / n;
    EXPECT_NEAR(integral, 1.0, 2e-3) << "mean " << c.mean << " log_std " << c.log_std;
    // p(a) = N(u; mean, std) / (scale (1 - tanh(u)^2)), u = atanh((a - bias) / scale)
    const double std = std::exp(c.log_std);
    for (int i = 0; i < n; i += 97) {
      const double y = (actions[i] - c.bias) / c.scale;
      if (std::abs(y) > 0.995) continue;  // the 1e-6 guard dominates at the edges
      const double u = std::atanh(y);
      const double expected = -0.5 * std::pow((u - c.mean) / std, 2) - std::log(std) -
                              0.5 * std::log(2 * M_PI) - std::log(c.scale * (1 - y * y));
      EXPECT_NEAR(log_pi[i], expected, 2e-3 + 1e-3 * std::abs(expected)) << "a = " << actions[i];
    }
  }
}

}  // namespace
}  // namespace ctxrl::rl
