#include "rl/amago/graph_step.h"

#include <vector>

#include "autodiff/ops/ops.h"
#include "autodiff/var.h"
#include "base/rng.h"
#include "gtest/gtest.h"
#include "tensor/random.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {
namespace {

using autodiff::Var;
using tensor::Tensor;

TEST(GraphStepTest, CompiledEqualsEagerInOutputsAndGradients) {
  Rng rng(1);
  const Var w = Var::Parameter(tensor::RandomNormal<float>({3, 4}, rng));
  const Var unused = Var::Parameter(tensor::RandomNormal<float>({2}, rng));
  auto fn = [&](const std::vector<Var>& in) {
    const Var y = autodiff::Tanh(autodiff::MatMul(in[0], w));
    return std::vector<Var>{autodiff::Sum(y * in[1]), y};  // a loss and a tensor output
  };
  GraphStep eager(fn, false), compiled(fn, true);
  for (int call = 0; call < 3; ++call) {
    const std::vector<Tensor> in = {tensor::RandomNormal<float>({5, 3}, rng),
                                    tensor::RandomNormal<float>({5, 4}, rng)};
    const std::vector<Tensor> e = eager.Run(in);
    eager.Backward({w, unused});
    const Tensor eager_grad = w.grad().Clone();
    EXPECT_FALSE(unused.grad().defined());
    const std::vector<Tensor>& c = compiled.Run(in);
    ASSERT_EQ(c.size(), 2u);
    EXPECT_EQ(c[0][0], e[0][0]);
    for (int64_t i = 0; i < e[1].size(); ++i) EXPECT_EQ(c[1][i], e[1][i]);
    compiled.Backward({w, unused});
    for (int64_t i = 0; i < eager_grad.size(); ++i) EXPECT_EQ(w.grad()[i], eager_grad[i]);
    EXPECT_FALSE(unused.grad().defined());
  }
  EXPECT_EQ(compiled.num_traces(), 1);
}

TEST(GraphStepTest, NewShapesTraceAgain) {
  const Var w = Var::Parameter(Tensor::Full({2, 2}, 0.5f));
  GraphStep step(
      [&](const std::vector<Var>& in) { return std::vector<Var>{autodiff::MatMul(in[0], w)}; },
      true);
  step.Run({Tensor::Full({3, 2}, 1.0f)});
  const std::vector<Tensor>& out = step.Run({Tensor::Full({4, 2}, 1.0f)});
  EXPECT_EQ(out[0].shape(), tensor::Shape({4, 2}));
  EXPECT_EQ(out[0][0], 1.0f);
  EXPECT_EQ(step.num_traces(), 2);
}

}  // namespace
}  // namespace ctxrl::rl::amago
