#include "nn/adam.h"

#include <cmath>

#include "autodiff/ops/ops.h"
#include "base/rng.h"
#include "gtest/gtest.h"
#include "nn/init.h"
#include "tensor/exact_math.h"
#include "tensor/gemm.h"
#include "tensor/random.h"

namespace ctxrl::nn {
namespace {

using autodiff::Var;
using tensor::Tensor;

AdamOptions Options(double learning_rate, double weight_decay = 0.0) {
  AdamOptions o;
  o.learning_rate = learning_rate;
  o.weight_decay = weight_decay;
  return o;
}

TEST(AdamTest, FirstStepMovesByLearningRateTimesSign) {
  // after one step m̂ = g and v̂ = g², so Δp = −lr·g / (|g| + ε)
  Var p = Var::Parameter(Tensor::FromVector({3}, std::vector<float>{1, 2, 3}));
  Adam adam({p}, Options(0.1));
  autodiff::Sum(p * Var::Constant(Tensor::FromVector({3}, std::vector<float>{4, -0.5f, 0})))
      .Backward();
  adam.Step();
  EXPECT_NEAR(p.value()[0], 1 - 0.1, 1e-6);
  EXPECT_NEAR(p.value()[1], 2 + 0.1, 1e-6);
  EXPECT_NEAR(p.value()[2], 3, 1e-6);  // zero gradient: no move
  EXPECT_EQ(adam.state()[0].step, 1);
}

TEST(AdamTest, SecondStepUsesBiasCorrectedMoments) {
  Var p = Var::Parameter(Tensor::FromVector({1}, std::vector<float>{0}));
  AdamOptions o = Options(0.01);  // β1 0.9, β2 0.999, ε 1e-8 by default
  Adam adam({p}, o);
  const float g1 = 2.0f, g2 = -1.0f;
  for (float g : {g1, g2}) {
    adam.ZeroGrad();
    autodiff::Sum(p * Var::Constant(Tensor::Full({1}, g))).Backward();
    adam.Step();
  }
  // by hand from the definition
  const double m = 0.9 * (0.1 * g1) + 0.1 * g2, v = 0.999 * (0.001 * g1 * g1) + 0.001 * g2 * g2;
  const double step1 = 0.01 * g1 / (std::abs(g1) + 1e-8);
  const double step2 = 0.01 * (m / (1 - 0.81)) / (std::sqrt(v / (1 - 0.999 * 0.999)) + 1e-8);
  EXPECT_NEAR(p.value()[0], -step1 - step2, 1e-6);
}

TEST(AdamTest, LargeParametersGetTheBitsOfTheWholeArrayFormula) {
  // Step reads large parameters in chunks; the update is elementwise, so every element must
  // get the bits of torch's formula evaluated over the whole array at once
  Rng rng(3);
  const int64_t n = 5 * 1024 + 37;  // several chunks and a partial one
  const Tensor start = tensor::RandomNormal<float>({n}, rng);
  Var p = Var::Parameter(start.Clone());
  const AdamOptions o = Options(1e-2, /*weight_decay=*/0.1);
  Adam adam({p}, o);
  Tensor expected = start.Clone(), m = Tensor::Zeros({n}), v = Tensor::Zeros({n});
  for (int step = 1; step <= 3; ++step) {
    const Tensor g = tensor::RandomNormal<float>({n}, rng);
    adam.ZeroGrad();
    autodiff::Sum(p * Var::Constant(g)).Backward();
    adam.Step();
    const float b1 = 0.9f, b2 = 0.999f, lr = 1e-2f;
    const float c1 = 1.0f - static_cast<float>(std::pow(0.9, step));
    const float c2 = 1.0f - static_cast<float>(std::pow(0.999, step));
    m.array() = b1 * m.array() + (1.0f - b1) * g.array();
    v.array() = b2 * v.array() + (1.0f - b2) * g.array().square();
    expected.array() *= static_cast<float>(1.0 - 1e-2 * 0.1);
    expected.array() -=
        (lr / c1) * m.array() / (v.array().unaryExpr(tensor::ExactSqrt()) / std::sqrt(c2) + 1e-8f);
  }
  for (int64_t i = 0; i < n; ++i) ASSERT_EQ(p.value()[i], expected[i]) << "element " << i;
}

TEST(AdamTest, ParametersWithoutGradientAreUntouched) {
  Var used = Var::Parameter(Tensor::Full({2}, 1.0f)),
      unused = Var::Parameter(Tensor::Full({2}, 1.0f));
  Adam adam({used, unused}, Options(0.1, 0.5));
  autodiff::Sum(used).Backward();
  adam.Step();
  EXPECT_EQ(unused.value()[0], 1.0f);
  EXPECT_EQ(adam.state()[1].step, 0);
  EXPECT_LT(used.value()[0], 1.0f);
}

TEST(AdamTest, DecoupledWeightDecayShrinksByLrTimesLambda) {
  Var p = Var::Parameter(Tensor::Full({1}, 2.0f));
  Adam adam({p}, Options(0.1, 0.5));
  autodiff::Sum(p * Var::Constant(Tensor::Zeros({1}))).Backward();  // a zero gradient
  adam.Step();
  EXPECT_NEAR(p.value()[0], 2.0 * (1 - 0.1 * 0.5), 1e-6);
}

TEST(AdamTest, FitsALinearRegressionToTheKnownSolution) {
  // y = X·w* + b*, noiseless: least squares has the unique solution (w*, b*)
  Rng rng(11);
  const Tensor x = tensor::RandomNormal<float>({256, 5}, rng);
  const Tensor w_true = Tensor::FromVector({5, 1}, std::vector<float>{1.5f, -2, 0.5f, 3, -1});
  Tensor y = tensor::MatMul(x, w_true);
  y.array() += 0.7f;
  Var w = Var::Parameter(UniformFanIn({5, 1}, 5, rng)), b = Var::Parameter(Tensor::Zeros({1}));
  Adam adam({w, b}, Options(0.05));
  for (int step = 0; step < 1500; ++step) {
    adam.ZeroGrad();
    autodiff::Mse(autodiff::MatMul(Var::Constant(x), w) + b, Var::Constant(y)).Backward();
    adam.Step();
  }
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(w.value()[i], w_true[i], 1e-3) << i;
  EXPECT_NEAR(b.value()[0], 0.7f, 1e-3);
}

}  // namespace
}  // namespace ctxrl::nn
