// Learning test: an LSTM infers a hidden property of a set of tokens, as the context encoder
// must infer a context from a window of transitions. Each sample has a hidden slope
// a ~ U(−2, 2) and 16 tokens (x, a·x + ε), x ~ U(−1, 1), ε ~ N(0, 0.05²), presented in a
// shuffled order; Linear(2 → 16) → LSTM(16, 32) → Linear(32 → 1) regresses a from the final
// h. With seed 1 and 600 Adam steps (batch 64, lr 3e-3) it must reach R² ≥ 0.99 on 1 000
// held-out samples (a constant predictor has R² 0; the noise caps it near 0.9995; seen:
// 0.9986 at step 600, 0.989 at step 400).
#include <cmath>
#include <cstdio>
#include <vector>

#include "autodiff/ops/ops.h"
#include "base/rng.h"
#include "gtest/gtest.h"
#include "nn/adam.h"
#include "nn/linear.h"
#include "nn/lstm.h"
#include "nn/window.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {
namespace {

using autodiff::Var;
using tensor::Tensor;

struct Batch {
  Tensor tokens;  // [n, 16, 2]
  Tensor slopes;  // [n, 1]
};

Batch MakeBatch(int64_t n, Rng& rng) {
  constexpr int64_t kTokens = 16;
  Batch b{Tensor::Empty({n, kTokens, 2}), Tensor::Empty({n, 1})};
  for (int64_t i = 0; i < n; ++i) {
    const double a = rng.Uniform(-2, 2);
    b.slopes[i] = static_cast<float>(a);
    for (int64_t t = 0; t < kTokens; ++t) {
      const double x = rng.Uniform(-1, 1);
      b.tokens[(i * kTokens + t) * 2] = static_cast<float>(x);
      b.tokens[(i * kTokens + t) * 2 + 1] = static_cast<float>(a * x + 0.05 * rng.Normal());
    }
  }
  return b;
}

TEST(LstmLearningTest, RegressesTheHiddenSlopeOfAShuffledSet) {
  Rng rng(1);
  Rng init = rng.Fork(1), data = rng.Fork(2), shuffle = rng.Fork(3), held_out = rng.Fork(4);
  const Linear embed(2, 16, /*bias=*/true, init);
  const Lstm lstm(16, 32, 1, init);
  const Linear head(32, 1, /*bias=*/true, init);
  ParameterSet params;
  params.Extend("embed", embed.parameters());
  params.Extend("lstm", lstm.parameters());
  params.Extend("head", head.parameters());
  AdamOptions options;
  options.learning_rate = 3e-3;
  Adam adam(params.vars(), options);
  const auto predict = [&](const Tensor& tokens, Rng* order) {
    Var x = Var::Constant(tokens);
    if (order != nullptr) x = ShuffleTokens(x, *order);
    return head.Forward(lstm.Forward(embed.Forward(x)).h[0]);
  };

  const Batch test = MakeBatch(1000, held_out);
  const auto r_squared = [&] {
    autodiff::NoGradScope no_grad;
    const Tensor p = predict(test.tokens, nullptr).value();
    double mean = 0, residual = 0, total = 0;
    for (int64_t i = 0; i < 1000; ++i) mean += test.slopes[i] / 1000.0;
    for (int64_t i = 0; i < 1000; ++i) {
      residual += std::pow(p[i] - test.slopes[i], 2);
      total += std::pow(test.slopes[i] - mean, 2);
    }
    return 1.0 - residual / total;
  };

  const double before = r_squared();
  for (int step = 1; step <= 600; ++step) {
    const Batch batch = MakeBatch(64, data);
    adam.ZeroGrad();
    autodiff::Mse(predict(batch.tokens, &shuffle), Var::Constant(batch.slopes)).Backward();
    adam.Step();
    if (step % 200 == 0) std::printf("step %d: held-out R^2 %.4f\n", step, r_squared());
  }
  const double after = r_squared();
  std::printf("R^2 before %.4f, after %.4f\n", before, after);
  EXPECT_LT(before, 0.2);
  EXPECT_GE(after, 0.99);
}

}  // namespace
}  // namespace ctxrl::nn
