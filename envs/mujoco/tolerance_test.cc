#include "envs/mujoco/tolerance.h"

#include <cmath>
#include <limits>

#include "gtest/gtest.h"

namespace ctxrl::envs::mujoco {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(ToleranceTest, OneInsideTheBoundsIncludingTheEdges) {
  EXPECT_EQ(Tolerance(0.0, {0.0, 0.0}, 2.0), 1.0);
  EXPECT_EQ(Tolerance(1.2, {1.2, kInf}, 0.6), 1.0);
  EXPECT_EQ(Tolerance(1e9, {1.2, kInf}, 0.6), 1.0);
  EXPECT_EQ(Tolerance(-0.5, {-0.5, 0.5}, 0.0), 1.0);
}

TEST(ToleranceTest, ZeroMarginIsAnIndicator) {
  EXPECT_EQ(Tolerance(0.50001, {-0.5, 0.5}, 0.0), 0.0);
  EXPECT_EQ(Tolerance(-3.0, {-0.5, 0.5}, 0.0), 0.0);
}

TEST(ToleranceTest, GaussianIsValueAtMarginToTheSquaredDistance) {
  // exp(-0.5 (d sqrt(-2 ln v))^2) = v^(d^2)
  EXPECT_NEAR(Tolerance(2.0, {0.0, 0.0}, 2.0), 0.1, 1e-15);                   // d = 1
  EXPECT_NEAR(Tolerance(-1.0, {0.0, 0.0}, 2.0), std::pow(0.1, 0.25), 1e-15);  // d = 1/2
  EXPECT_NEAR(Tolerance(-4.0, {0.0, 0.0}, 2.0), 1e-4, 1e-15);                 // d = 2
  // walker standing: torso at 0.9 m, bounds [1.2, inf), margin 0.6 -> d = 1/2
  EXPECT_NEAR(Tolerance(0.9, {1.2, kInf}, 0.6), std::pow(0.1, 0.25), 1e-12);
  // another value at the margin: v = 0.5, d = 3 -> 0.5^9
  EXPECT_NEAR(Tolerance(4.0, {0.0, 1.0}, 1.0, Sigmoid::kGaussian, 0.5), 1.0 / 512.0, 1e-15);
}

TEST(ToleranceTest, LinearFallsStraightToZero) {
  // walker move: bounds [1, inf), margin 0.5, value 0.5 at the margin
  auto move = [](double v) { return Tolerance(v, {1.0, kInf}, 0.5, Sigmoid::kLinear, 0.5); };
  EXPECT_DOUBLE_EQ(move(0.75), 0.75);  // d = 1/2: 1 - 0.5 * 0.5
  EXPECT_DOUBLE_EQ(move(0.5), 0.5);    // d = 1
  EXPECT_DOUBLE_EQ(move(0.25), 0.25);  // d = 3/2
  EXPECT_EQ(move(0.0), 0.0);           // d = 2: 1 - 2 * 0.5 = 0, cut to 0
  EXPECT_EQ(move(-3.0), 0.0);
  EXPECT_EQ(move(2.0), 1.0);
}

TEST(ToleranceTest, QuadraticIsAParabolaCutAtItsRoot) {
  // cartpole small_control: margin 1, value 0 at the margin -> 1 - u^2 on [-1, 1]
  auto control = [](double u) { return Tolerance(u, {0.0, 0.0}, 1.0, Sigmoid::kQuadratic, 0.0); };
  EXPECT_DOUBLE_EQ(control(0.5), 0.75);
  EXPECT_DOUBLE_EQ(control(-0.3), 1.0 - 0.09);
  EXPECT_EQ(control(1.0), 0.0);
  EXPECT_EQ(control(-1.5), 0.0);
  // v = 0.75: 1 - d^2 / 4, d = 1 -> 0.75
  EXPECT_DOUBLE_EQ(Tolerance(3.0, {0.0, 2.0}, 1.0, Sigmoid::kQuadratic, 0.75), 0.75);
}

TEST(ToleranceDeathTest, RejectsInvertedBoundsAndNegativeMargin) {
  EXPECT_DEATH(Tolerance(0.0, {1.0, 0.0}, 1.0), "bounds");
  EXPECT_DEATH(Tolerance(0.0, {0.0, 0.0}, -1.0), "margin");
  EXPECT_DEATH(Tolerance(2.0, {0.0, 0.0}, 1.0, Sigmoid::kGaussian, 0.0), "value_at_margin");
}

}  // namespace
}  // namespace ctxrl::envs::mujoco
