#include "nn/hypernetwork.h"

#include <vector>

#include "autodiff/gradient_check.h"
#include "autodiff/ops/ops.h"
#include "base/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nn/adapter.h"
#include "tensor/random.h"

namespace ctxrl::nn {
namespace {

using autodiff::DVar;
using autodiff::Var;
using tensor::Tensor;

TEST(HyperNetworkTest, DmaShSizesMatchTheReference) {
  Rng rng(1);
  HyperNetwork hnet(8, AdapterParameterShapes(256, 32), rng);
  EXPECT_EQ(hnet.num_generated(), 16672);
  ASSERT_EQ(hnet.mlp().layers().size(), 3u);
  EXPECT_EQ(hnet.mlp().layers()[0].weight().shape(), tensor::Shape({64, 8}));
  EXPECT_EQ(hnet.mlp().layers()[2].weight().shape(), tensor::Shape({16672, 64}));
  // output layer 64·16 672 + 16 672 ≈ 1.08 M parameters (docs/methods.md)
  EXPECT_EQ(hnet.parameters().NumElements(), 8 * 64 + 64 + 64 * 64 + 64 + 64 * 16672 + 16672);
  const GeneratedWeights<float> w =
      hnet.Forward(Var::Constant(tensor::RandomNormal<float>({5, 8}, rng)));
  EXPECT_EQ(w.Get("W1").shape(), tensor::Shape({5, 32, 256}));
  EXPECT_EQ(w.Get("b1").shape(), tensor::Shape({5, 32}));
  EXPECT_EQ(w.Get("W2").shape(), tensor::Shape({5, 256, 32}));
  EXPECT_EQ(w.Get("b2").shape(), tensor::Shape({5, 256}));
}

TEST(HyperNetworkTest, FlatOutputIsSplitInOrderRowMajor) {
  // a hypernetwork whose output is its last bias: flat index i holds the value i
  Rng rng(2);
  HyperNetwork hnet(
      2, {{"W1", tensor::Shape({2, 3})}, {"b1", tensor::Shape({2})}, {"W2", tensor::Shape({3, 2})}},
      rng, {4});
  const Linear& last = hnet.mlp().layers().back();
  last.weight().value().SetZero();
  for (int64_t i = 0; i < 14; ++i) last.bias().value()[i] = static_cast<float>(i);
  const GeneratedWeights<float> w =
      hnet.Forward(Var::Constant(tensor::RandomNormal<float>({2, 2}, rng)));
  const Tensor w1 = w.Get("W1").value(), b1 = w.Get("b1").value(), w2 = w.Get("W2").value();
  // W1[out=1, in=2] is flat index 1·3 + 2 = 5, in every sample
  EXPECT_EQ(w1[5], 5.0f);
  EXPECT_EQ(w1[6 + 5], 5.0f);
  EXPECT_EQ(b1[1], 7.0f);
  EXPECT_EQ(w2[0], 8.0f);
  EXPECT_EQ(w2[2 * 2 + 1], 13.0f);  // W2[2, 1]
}

TEST(HyperNetworkTest, BlockwiseOutputEqualsSplittingTheFlatOutput) {
  Rng rng(6);
  HyperNetwork hnet(8, AdapterParameterShapes(16, 4), rng, {64, 64});
  const Var z = Var::Constant(tensor::RandomNormal<float>({5, 8}, rng));
  const GeneratedWeights<float> blockwise = hnet.Forward(z);
  const GeneratedWeights<float> split = SplitGenerated(hnet.mlp().Forward(z), hnet.targets());
  ASSERT_EQ(blockwise.names, split.names);
  for (size_t i = 0; i < split.tensors.size(); ++i) {
    ASSERT_EQ(blockwise.tensors[i].shape(), split.tensors[i].shape());
    for (int64_t j = 0; j < split.tensors[i].value().size(); ++j) {
      EXPECT_NEAR(blockwise.tensors[i].value()[j], split.tensors[i].value()[j], 1e-5);
    }
  }
}

TEST(HyperNetworkTest, DetachedWeightsStopGradientsOnTheConsumerSide) {
  Rng rng(3);
  HyperNetwork hnet(4, AdapterParameterShapes(6, 2), rng, {5, 5});
  const GeneratedWeights<float> w =
      hnet.Forward(Var::Constant(tensor::RandomNormal<float>({3, 4}, rng)));
  const Var h = Var::Parameter(tensor::RandomNormal<float>({3, 6}, rng));
  // a consumer (say a critic) through the detached weights: nothing reaches the hypernetwork
  autodiff::Sum(ApplyAdapter(h, w.Detached())).Backward();
  for (const auto& e : hnet.parameters().entries()) EXPECT_FALSE(e.var.grad().defined()) << e.name;
  EXPECT_TRUE(h.grad().defined());
  // the owner (the dynamics model) through the same weights: every parameter gets a gradient
  autodiff::Sum(ApplyAdapter(h, w)).Backward();
  for (const auto& e : hnet.parameters().entries()) EXPECT_TRUE(e.var.grad().defined()) << e.name;
}

TEST(HyperNetworkTest, GradientMatchesCentralDifferencesThroughSplitAndAdapter) {
  Rng rng(4);
  const std::vector<GeneratedShape> shapes = AdapterParameterShapes(3, 2);  // 3·2·2 + 2 + 3 = 17
  const auto fn = [shapes](const std::vector<DVar>& v) {
    const GeneratedWeights<double> w =
        HyperNetworkForward<double>(v[0], {{v[1], v[2]}, {v[3], v[4]}}, shapes);
    return ApplyAdapter(v[5], w);
  };
  EXPECT_THAT(
      autodiff::testing::CheckGradient(
          fn, {tensor::RandomNormal<double>({2, 3}, rng), tensor::RandomNormal<double>({4, 3}, rng),
               tensor::RandomNormal<double>({4}, rng), tensor::RandomNormal<double>({17, 4}, rng),
               tensor::RandomNormal<double>({17}, rng), tensor::RandomNormal<double>({2, 3}, rng)}),
      autodiff::testing::GradientWithin(1e-5, 1e-7));
}

TEST(HyperNetworkDeathTest, UnknownNameListsTheKnownOnes) {
  Rng rng(5);
  HyperNetwork hnet(2, AdapterParameterShapes(4, 2), rng, {3});
  const GeneratedWeights<float> w = hnet.Forward(Var::Constant(Tensor::Zeros({1, 2})));
  EXPECT_DEATH(w.Get("W3"), "'W3'; have: W1, b1, W2, b2");
}

}  // namespace
}  // namespace ctxrl::nn
