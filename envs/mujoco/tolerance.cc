#include "envs/mujoco/tolerance.h"

#include <cmath>

#include "base/check.h"

namespace ctxrl::envs::mujoco {

double Tolerance(double x, ToleranceBounds bounds, double margin, Sigmoid sigmoid,
                 double value_at_margin) {
  CTXRL_CHECK_LE(bounds.lower, bounds.upper) << "Tolerance bounds";
  CTXRL_CHECK_GE(margin, 0.0) << "Tolerance margin";
  if (bounds.lower <= x && x <= bounds.upper) return 1.0;
  if (margin == 0.0) return 0.0;

  const double d = (x < bounds.lower ? bounds.lower - x : x - bounds.upper) / margin;
  const double v = value_at_margin;
  switch (sigmoid) {
    case Sigmoid::kGaussian: {
      CTXRL_CHECK(v > 0.0 && v < 1.0) << "gaussian value_at_margin " << v << " not in (0, 1)";
      const double scale = std::sqrt(-2.0 * std::log(v));
      return std::exp(-0.5 * (d * scale) * (d * scale));
    }
    case Sigmoid::kLinear: {
      CTXRL_CHECK(v >= 0.0 && v < 1.0) << "linear value_at_margin " << v << " not in [0, 1)";
      const double scaled = d * (1.0 - v);
      return scaled < 1.0 ? 1.0 - scaled : 0.0;
    }
    case Sigmoid::kQuadratic: {
      CTXRL_CHECK(v >= 0.0 && v < 1.0) << "quadratic value_at_margin " << v << " not in [0, 1)";
      const double scaled = d * std::sqrt(1.0 - v);
      return scaled < 1.0 ? 1.0 - scaled * scaled : 0.0;
    }
  }
  CTXRL_CHECK(false) << "unknown sigmoid";
  return 0.0;
}

}  // namespace ctxrl::envs::mujoco
