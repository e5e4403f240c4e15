// Fits y = 3x - 2 from 256 noisy samples with ctxrl's autodiff and Adam, as a project that
// takes ctxrl as a dependency would: eagerly, then through a compiled graph.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "autodiff/compiled_graph.h"
#include "autodiff/ops/ops.h"
#include "autodiff/var.h"
#include "gtest/gtest.h"
#include "nn/adam.h"
#include "tensor/tensor.h"

namespace {

using ctxrl::autodiff::MatMul;
using ctxrl::autodiff::Mse;
using ctxrl::autodiff::Var;
using ctxrl::tensor::Tensor;

constexpr int64_t kSamples = 256;
constexpr float kSlope = 3.0f, kIntercept = -2.0f;
constexpr float kNoise = 0.1f;  // uniform in [-kNoise, kNoise]: variance kNoise^2 / 3

// uniform in [lo, hi) from the generator's top 24 bits: our own sampler, since
// std::uniform_real_distribution differs between standard libraries
float Uniform(std::mt19937_64& rng, float lo, float hi) {
  return lo + (hi - lo) * static_cast<float>(rng() >> 40) / static_cast<float>(1 << 24);
}

struct Data {
  Tensor x = Tensor::Empty({kSamples, 1});  // [kSamples, 1]
  Tensor y = Tensor::Empty({kSamples, 1});  // [kSamples, 1]
};

Data NoisyLine(uint64_t seed) {
  std::mt19937_64 rng(seed);
  Data data;
  for (int64_t i = 0; i < kSamples; ++i) {
    data.x[i] = Uniform(rng, -1, 1);
    data.y[i] = kSlope * data.x[i] + kIntercept + Uniform(rng, -kNoise, kNoise);
  }
  return data;
}

ctxrl::nn::AdamOptions LearningRate(double learning_rate) {
  ctxrl::nn::AdamOptions options;
  options.learning_rate = learning_rate;
  return options;
}

TEST(FitLineTest, EagerAdamRecoversSlopeAndIntercept) {
  const Data data = NoisyLine(/*seed=*/1);
  Var w = Var::Parameter(Tensor::Zeros({1, 1}), "w"), b = Var::Parameter(Tensor::Zeros({1}), "b");
  ctxrl::nn::Adam adam({w, b}, LearningRate(0.05));
  const Var x = Var::Constant(data.x), y = Var::Constant(data.y);
  double first_loss = 0, loss = 0;
  for (int step = 0; step < 1000; ++step) {
    adam.ZeroGrad();  // gradients accumulate across backward passes
    Var mse = Mse(MatMul(x, w) + b, y);
    loss = mse.value().item();
    if (step == 0) first_loss = loss;
    mse.Backward();
    adam.Step();
  }
  // the least-squares fit is within ~noise / sqrt(n) of the truth, and its loss is the noise
  EXPECT_GT(first_loss, 1.0);
  EXPECT_LT(loss, 1.5 * kNoise * kNoise / 3);
  EXPECT_NEAR(w.value().item(), kSlope, 0.02);
  EXPECT_NEAR(b.value().item(), kIntercept, 0.02);
}

TEST(FitLineTest, CompiledGraphTakesTheSameStepsAsEager) {
  const Data data = NoisyLine(/*seed=*/2);
  Var eager_w = Var::Parameter(Tensor::Zeros({1, 1})), eager_b = Var::Parameter(Tensor::Zeros({1}));
  Var graph_w = Var::Parameter(Tensor::Zeros({1, 1})), graph_b = Var::Parameter(Tensor::Zeros({1}));
  ctxrl::nn::Adam eager_adam({eager_w, eager_b}, LearningRate(0.05));
  ctxrl::nn::Adam graph_adam({graph_w, graph_b}, LearningRate(0.05));
  // data are graph inputs; the parameters are read in place, so Adam's updates are seen
  auto graph = ctxrl::autodiff::CompiledGraph::Trace(
      [&](const std::vector<Var>& in) {
        return std::vector<Var>{Mse(MatMul(in[0], graph_w) + graph_b, in[1])};
      },
      {data.x.shape(), data.y.shape()});
  const Var x = Var::Constant(data.x), y = Var::Constant(data.y);
  for (int step = 0; step < 300; ++step) {
    eager_adam.ZeroGrad();
    Mse(MatMul(x, eager_w) + eager_b, y).Backward();
    eager_adam.Step();
    ASSERT_TRUE(graph.Forward({data.x, data.y}).ok());
    graph.Backward();  // overwrites the gradients: no ZeroGrad
    graph_adam.Step();
  }
  // same kernels in the same order: bit-identical, not merely close
  EXPECT_EQ(graph_w.value().item(), eager_w.value().item());
  EXPECT_EQ(graph_b.value().item(), eager_b.value().item());
  EXPECT_NEAR(graph_w.value().item(), kSlope, 0.05);
}

}  // namespace
