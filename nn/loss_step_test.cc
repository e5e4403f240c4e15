#include "nn/loss_step.h"

#include <cmath>
#include <vector>

#include "autodiff/ops/ops.h"
#include "base/rng.h"
#include "gtest/gtest.h"
#include "nn/adam.h"
#include "nn/mlp.h"
#include "tensor/random.h"

namespace ctxrl::nn {
namespace {

using autodiff::Var;
using tensor::Tensor;

std::vector<std::vector<float>> Values(const ParameterSet& parameters) {
  std::vector<std::vector<float>> out;
  for (const auto& entry : parameters.entries()) out.push_back(entry.var.value().ToVector());
  return out;
}

// A regression step with a second (metric) output, run eagerly and compiled from the same
// initialisation on the same batches, batch sizes changing midway.
TEST(LossStepTest, CompiledStepsAreBitIdenticalToEagerAndRetraceForNewShapes) {
  Rng init_a(1), init_b(1);
  const Mlp eager_net({3, 16, 1}, init_a), compiled_net({3, 16, 1}, init_b);
  Adam eager_adam(eager_net.parameters().vars(), AdamOptions{});
  Adam compiled_adam(compiled_net.parameters().vars(), AdamOptions{});
  auto fn_for = [](const Mlp& net) {
    return [&net](const std::vector<Var>& in) {
      const Var prediction = net.Forward(in[0]);
      return std::vector<Var>{autodiff::Mse(prediction, in[1]), autodiff::Mean(prediction)};
    };
  };
  LossStep eager(fn_for(eager_net), /*compiled=*/false);
  LossStep compiled(fn_for(compiled_net), /*compiled=*/true);
  Rng data(2);
  double first_loss = 0, last_loss = 0;
  for (int step = 0; step < 30; ++step) {
    const int64_t batch = step < 20 ? 8 : 5;  // a new shape: traced again
    const Tensor x = tensor::RandomNormal<float>({batch, 3}, data);
    Tensor y = Tensor::Empty({batch, 1});
    for (int64_t i = 0; i < batch; ++i) y[i] = x.at(i, 0) - 2 * x.at(i, 1);
    const std::vector<Tensor> inputs = {x, y};
    const absl::Span<const double> e_values = eager.Evaluate(inputs);
    const std::vector<double> e(e_values.begin(), e_values.end());
    const absl::Span<const double> c_values = compiled.Evaluate(inputs);
    const std::vector<double> c(c_values.begin(), c_values.end());
    ASSERT_EQ(e, c) << "step " << step;
    eager.Apply(eager_adam);
    compiled.Apply(compiled_adam);
    ASSERT_EQ(Values(eager_net.parameters()), Values(compiled_net.parameters())) << step;
    if (step == 0) first_loss = e[0];
    last_loss = e[0];
  }
  EXPECT_EQ(compiled.num_traces(), 2);
  EXPECT_LT(last_loss, first_loss);  // it is training
}

TEST(LossStepTest, TensorOutputsAreReadableAfterApplyInBothModes) {
  for (const bool compiled : {false, true}) {
    Rng init(3), data(4);
    const Mlp net({2, 8, 1}, init);
    Adam adam(net.parameters().vars(), AdamOptions{});
    LossStep step(
        [&net](const std::vector<Var>& in) {
          const Var prediction = net.Forward(in[0]);
          return std::vector<Var>{autodiff::Mse(prediction, in[1]), prediction};
        },
        compiled);
    const Tensor x = tensor::RandomNormal<float>({6, 2}, data);
    const Tensor y = Tensor::Zeros({6, 1});
    const absl::Span<const double> values = step.Evaluate(std::vector<Tensor>{x, y});
    EXPECT_TRUE(std::isnan(values[1])) << compiled;  // a [6, 1] metric has no single value
    const std::vector<float> before = step.output(1).ToVector();
    step.Apply(adam);
    // the prediction of this Evaluate, not of the updated network
    EXPECT_EQ(step.output(1).ToVector(), before) << compiled;
    // while the network itself moved
    EXPECT_NE(net.Forward(Var::Constant(x)).value().ToVector(), before) << compiled;
  }
}

}  // namespace
}  // namespace ctxrl::nn
