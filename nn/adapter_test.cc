#include "nn/adapter.h"

#include <algorithm>
#include <vector>

#include "autodiff/gradient_check.h"
#include "base/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tensor/random.h"

namespace ctxrl::nn {
namespace {

using autodiff::DVar;
using autodiff::Var;
using tensor::Tensor;

TEST(AdapterTest, ShapesAreHypnettorchsOrderAnd16672ForTheTrunk) {
  const std::vector<GeneratedShape> s = AdapterParameterShapes(256, 32);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].name, "W1");
  EXPECT_EQ(s[0].shape, tensor::Shape({32, 256}));
  EXPECT_EQ(s[3].name, "b2");
  EXPECT_EQ(NumGenerated(s), 16672);
}

TEST(AdapterTest, BatchedAdapterEqualsAPerSampleLoop) {
  Rng rng(1);
  const int64_t batch = 7, f = 256, k = 32;
  const Tensor h = tensor::RandomNormal<float>({batch, f}, rng);
  const Tensor w1 = tensor::RandomNormal<float>({batch, k, f}, rng, 0, 0.1);
  const Tensor b1 = tensor::RandomNormal<float>({batch, k}, rng);
  const Tensor w2 = tensor::RandomNormal<float>({batch, f, k}, rng, 0, 0.2);
  const Tensor b2 = tensor::RandomNormal<float>({batch, f}, rng);
  GeneratedWeights<float> w;
  w.names = {"W1", "b1", "W2", "b2"};
  w.tensors = {Var::Constant(w1), Var::Constant(b1), Var::Constant(w2), Var::Constant(b2)};
  const Tensor y = ApplyAdapter(Var::Constant(h), w).value();
  ASSERT_EQ(y.shape(), tensor::Shape({batch, f}));
  for (int64_t b = 0; b < batch; ++b) {
    // the reference's per-sample application, in double
    std::vector<double> u(static_cast<size_t>(k));
    for (int64_t i = 0; i < k; ++i) {
      double s = b1[b * k + i];
      for (int64_t j = 0; j < f; ++j) s += double{w1[(b * k + i) * f + j]} * h[b * f + j];
      u[static_cast<size_t>(i)] = std::max(s, 0.0);
    }
    for (int64_t j = 0; j < f; ++j) {
      double a = b2[b * f + j];
      for (int64_t i = 0; i < k; ++i)
        a += double{w2[(b * f + j) * k + i]} * u[static_cast<size_t>(i)];
      EXPECT_NEAR(y[b * f + j], std::max(double{h[b * f + j]} + a, 0.0), 1e-4) << b << ", " << j;
    }
  }
}

TEST(AdapterTest, GradientMatchesCentralDifferencesWithPerSampleWeights) {
  Rng rng(2);
  const int64_t batch = 3, f = 4, k = 2;
  const auto fn = [](const std::vector<DVar>& v) {
    return AdapterForward(v[0], v[1], v[2], v[3], v[4]);
  };
  EXPECT_THAT(
      autodiff::testing::CheckGradient(fn, {tensor::RandomNormal<double>({batch, f}, rng),
                                            tensor::RandomNormal<double>({batch, k, f}, rng),
                                            tensor::RandomNormal<double>({batch, k}, rng),
                                            tensor::RandomNormal<double>({batch, f, k}, rng),
                                            tensor::RandomNormal<double>({batch, f}, rng)}),
      autodiff::testing::GradientWithin(1e-6, 1e-8));
}

TEST(AdapterDeathTest, WeightsForAnotherBatchAreNamed) {
  const Var h = Var::Constant(Tensor::Zeros({2, 4}));
  const Var w1 = Var::Constant(Tensor::Zeros({3, 2, 4}));
  EXPECT_DEATH(AdapterForward(h, w1, w1, w1, w1), "W1 \\[3, 2, 4\\] for input \\[2, 4\\]");
}

}  // namespace
}  // namespace ctxrl::nn
