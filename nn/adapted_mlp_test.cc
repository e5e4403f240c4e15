#include "nn/adapted_mlp.h"

#include <vector>

#include "autodiff/ops/ops.h"
#include "base/rng.h"
#include "gtest/gtest.h"
#include "nn/hypernetwork.h"
#include "nn/mlp.h"
#include "tensor/random.h"

namespace ctxrl::nn {
namespace {

using autodiff::Var;
using tensor::Tensor;

bool BitEqual(const Tensor& a, const Tensor& b) {
  if (a.shape() != b.shape()) return false;
  for (int64_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) return false;
  }
  return true;
}

TEST(AdaptedMlpTest, WithoutASlotItIsTheMlpDrawnFromTheSameStream) {
  Rng a(3), b(3), data(4);
  const AdaptedMlp net(/*input=*/5, {16, 16}, {{"q", 1}}, /*adapter_slot=*/false, a);
  const Mlp mlp({5, 16, 16, 1}, b);
  const Var x = Var::Constant(tensor::RandomNormal<float>({7, 5}, data));
  EXPECT_TRUE(BitEqual(net.Forward(x)[0].value(), mlp.Forward(x).value()));
  std::vector<std::string> names;
  for (const auto& entry : net.parameters().entries()) names.push_back(entry.name);
  EXPECT_EQ(names, (std::vector<std::string>{"trunk.0.weight", "trunk.0.bias", "trunk.1.weight",
                                             "trunk.1.bias", "q.weight", "q.bias"}));
}

TEST(AdaptedMlpTest, TheSlotDropsTheTrunksLastReluAndAppliesTheAdapterBeforeEveryHead) {
  Rng rng(5);
  const AdaptedMlp net(3, {8, 8}, {{"mean", 2}, {"log_std", 2}}, /*adapter_slot=*/true, rng);
  const HyperNetwork hnet(/*condition=*/2, AdapterParameterShapes(8, 4), rng, {6});
  const Var x = Var::Constant(tensor::RandomNormal<float>({5, 3}, rng));
  const Var z = Var::Constant(tensor::RandomNormal<float>({5, 2}, rng));
  const GeneratedWeights<float> w = hnet.Forward(z);
  const std::vector<Var> out = net.Forward(x, w);
  // by hand: Linear, ReLU, Linear (no ReLU), ReLU(h + A(h)), heads
  const Var h = ApplyAdapter(net.trunk().layers()[1].Forward(
                                 autodiff::Relu(net.trunk().layers()[0].Forward(x))),
                             w);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(BitEqual(out[0].value(), net.heads()[0].Forward(h).value()));
  EXPECT_TRUE(BitEqual(out[1].value(), net.heads()[1].Forward(h).value()));
  // the factored form of the same weights gives the same outputs up to rounding
  const Tensor factored = net.Forward(x, hnet.Factored(z))[0].value();
  for (int64_t i = 0; i < factored.size(); ++i) EXPECT_NEAR(factored[i], out[0].value()[i], 1e-5);
}

TEST(AdaptedMlpTest, FrozenNetworksPassGradientsToTheirInputsButNotToTheirParameters) {
  Rng rng(6);
  const AdaptedMlp net(3, {8}, {{"q", 1}}, /*adapter_slot=*/false, rng);
  const Var x = Var::Parameter(tensor::RandomNormal<float>({4, 3}, rng));
  autodiff::Sum(net.Forward(x, {}, /*frozen=*/true)[0]).Backward();
  EXPECT_TRUE(x.grad().defined());
  for (const auto& entry : net.parameters().entries()) {
    EXPECT_FALSE(entry.var.grad().defined()) << entry.name;
  }
  // not frozen: the same loss reaches every parameter, and x's gradient is the same
  const Tensor frozen_grad = x.grad().Clone();
  x.ZeroGrad();
  autodiff::Sum(net.Forward(x)[0]).Backward();
  EXPECT_TRUE(BitEqual(x.grad(), frozen_grad));
  for (const auto& entry : net.parameters().entries()) {
    EXPECT_TRUE(entry.var.grad().defined()) << entry.name;
  }
}

TEST(AdaptedMlpTest, NetworksSharingAdapterWeightsGetWhatEachGetsAloneGradientsIncluded) {
  Rng rng(8);
  const AdaptedMlp a(3, {8, 8}, {{"q", 1}}, /*adapter_slot=*/true, rng);
  const AdaptedMlp b(5, {8, 8}, {{"q", 1}}, /*adapter_slot=*/true, rng);
  const HyperNetwork hnet(2, AdapterParameterShapes(8, 4), rng, {6});
  const Var xa = Var::Parameter(tensor::RandomNormal<float>({6, 3}, rng));
  const Var xb = Var::Parameter(tensor::RandomNormal<float>({6, 5}, rng));
  // constant weights: each backward pass below frees its graph, so nothing may be shared
  const GeneratedWeights<float> w =
      hnet.Forward(Var::Constant(tensor::RandomNormal<float>({6, 2}, rng))).Detached();
  for (const bool frozen : {false, true}) {
    const std::vector<std::vector<Var>> together =
        AdaptedMlp::ForwardSharingAdapter({&a, &b}, {xa, xb}, w, {frozen, frozen});
    const Var alone_a = a.Forward(xa, w, frozen)[0], alone_b = b.Forward(xb, w, frozen)[0];
    for (int64_t i = 0; i < 6; ++i) {
      EXPECT_NEAR(together[0][0].value()[i], alone_a.value()[i], 1e-5);
      EXPECT_NEAR(together[1][0].value()[i], alone_b.value()[i], 1e-5);
    }
    // the inputs' gradients (and the parameters', when not frozen) agree too
    xa.ZeroGrad();
    xb.ZeroGrad();
    a.parameters().ZeroGrad();
    autodiff::Sum(together[0][0] * 2.0 + together[1][0]).Backward();
    const Tensor ga = xa.grad().Clone(), gb = xb.grad().Clone();
    const std::vector<std::string> reached = a.parameters().NamesWithGradient();
    xa.ZeroGrad();
    xb.ZeroGrad();
    a.parameters().ZeroGrad();
    autodiff::Sum(a.Forward(xa, w, frozen)[0] * 2.0 + b.Forward(xb, w, frozen)[0]).Backward();
    for (int64_t i = 0; i < ga.size(); ++i) EXPECT_NEAR(ga[i], xa.grad()[i], 1e-5);
    for (int64_t i = 0; i < gb.size(); ++i) EXPECT_NEAR(gb[i], xb.grad()[i], 1e-5);
    EXPECT_EQ(reached, a.parameters().NamesWithGradient()) << frozen;
    EXPECT_EQ(reached.empty(), frozen);
  }
}

TEST(AdaptedMlpDeathTest, AdapterWeightsMustMatchTheSlot) {
  Rng rng(7);
  const AdaptedMlp plain(3, {8}, {{"q", 1}}, /*adapter_slot=*/false, rng);
  const AdaptedMlp slotted(3, {8}, {{"q", 1}}, /*adapter_slot=*/true, rng);
  const HyperNetwork hnet(2, AdapterParameterShapes(8, 4), rng, {6});
  const Var x = Var::Constant(Tensor::Zeros({2, 3}));
  const GeneratedWeights<float> w = hnet.Forward(Var::Constant(Tensor::Zeros({2, 2})));
  EXPECT_DEATH(plain.Forward(x, w), "without an adapter slot given adapter weights");
  EXPECT_DEATH(slotted.Forward(x), "with an adapter slot given none");
}

}  // namespace
}  // namespace ctxrl::nn
