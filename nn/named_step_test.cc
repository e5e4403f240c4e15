#include "nn/named_step.h"

#include <tuple>
#include <vector>

#include "autodiff/ops/ops.h"
#include "autodiff/var.h"
#include "base/rng.h"
#include "gtest/gtest.h"
#include "nn/adam.h"
#include "tensor/random.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {
namespace {

using autodiff::Var;
using tensor::Tensor;

template <typename T>
struct Inputs {
  T x, target;
  auto Fields() { return std::tie(x, target); }
};

template <typename T>
struct Outputs {
  T loss, hidden;
  auto Fields() { return std::tie(loss, hidden); }
};

TEST(NamedFieldsTest, FlattenAndUnflattenKeepFieldsOrder) {
  std::vector<int> flat = {7};
  FlattenFields(Inputs<int>{1, 2}, flat);
  EXPECT_EQ(flat, (std::vector<int>{1, 2}));
  const Inputs<int> back = UnflattenFields<Inputs<int>>(std::vector<int>{0, 3, 4}, 1);
  EXPECT_EQ(back.x, 3);
  EXPECT_EQ(back.target, 4);
}

template <typename T>
struct WithList {
  T first;
  std::vector<T> rest;
  auto Fields() { return std::tie(first, rest); }
};

TEST(NamedFieldsTest, ALastListFieldTakesTheRest) {
  std::vector<int> flat;
  FlattenFields(WithList<int>{1, {2, 3, 4}}, flat);
  EXPECT_EQ(flat, (std::vector<int>{1, 2, 3, 4}));
  const WithList<int> back = UnflattenFields<WithList<int>>(std::vector<int>{5, 6, 7});
  EXPECT_EQ(back.first, 5);
  EXPECT_EQ(back.rest, (std::vector<int>{6, 7}));
  EXPECT_TRUE(UnflattenFields<WithList<int>>(std::vector<int>{5}).rest.empty());
}

// Both modes give the same named outputs and gradients; Backward leaves no gradient on a
// parameter the function does not read.
TEST(NamedStepTest, CompiledEqualsEagerByNameAndBackwardZeroesUnreadParameters) {
  Rng rng(1);
  const Var w = Var::Parameter(tensor::RandomNormal<float>({3, 4}, rng));
  const Var unused = Var::Parameter(tensor::RandomNormal<float>({2}, rng));
  const auto fn = [&](const Inputs<Var>& in) -> Outputs<Var> {
    const Var h = autodiff::Tanh(autodiff::MatMul(in.x, w));
    return {autodiff::Sum(h * in.target), h};
  };
  NamedStep<Inputs, Outputs> eager(fn, false), compiled(fn, true);
  for (int call = 0; call < 3; ++call) {
    const Inputs<Tensor> in{tensor::RandomNormal<float>({5, 3}, rng),
                            tensor::RandomNormal<float>({5, 4}, rng)};
    const Outputs<Tensor> e = eager.Run(in);
    const std::vector<float> eager_hidden = e.hidden.ToVector();
    eager.Backward({w, unused});
    const std::vector<float> eager_grad = w.grad().ToVector();
    EXPECT_FALSE(unused.grad().defined());
    const Outputs<Tensor>& c = compiled.Run(in);
    EXPECT_EQ(c.loss[0], e.loss[0]);
    EXPECT_EQ(c.hidden.ToVector(), eager_hidden);
    compiled.Backward({w, unused});
    EXPECT_EQ(w.grad().ToVector(), eager_grad);
    EXPECT_FALSE(unused.grad().defined());
  }
  EXPECT_EQ(compiled.num_traces(), 1);
}

// Apply steps the optimizer on the first output; new input shapes trace again.
TEST(NamedStepTest, ApplyStepsOnTheLossAndNewShapesTraceAgain) {
  const Var w = Var::Parameter(Tensor::Full({2, 1}, 0.5f));
  Adam adam({w}, AdamOptions{});
  NamedStep<Inputs, Outputs> step(
      [&](const Inputs<Var>& in) -> Outputs<Var> {
        const Var p = autodiff::MatMul(in.x, w);
        return {autodiff::Mse(p, in.target), p};
      },
      true);
  const Outputs<Tensor>& first = step.Run({Tensor::Full({3, 2}, 1.0f), Tensor::Zeros({3, 1})});
  EXPECT_EQ(first.hidden.shape(), tensor::Shape({3, 1}));
  EXPECT_EQ(first.loss[0], 1.0f);  // (0.5 + 0.5)^2
  step.Apply(adam);
  EXPECT_LT(w.value()[0], 0.5f);
  const Outputs<Tensor>& second = step.Run({Tensor::Full({4, 2}, 1.0f), Tensor::Zeros({4, 1})});
  EXPECT_EQ(second.hidden.shape(), tensor::Shape({4, 1}));
  EXPECT_LT(second.loss[0], 1.0f);
  EXPECT_EQ(step.num_traces(), 2);
}

}  // namespace
}  // namespace ctxrl::nn
