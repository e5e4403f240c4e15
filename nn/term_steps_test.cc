#include "nn/term_steps.h"

#include <memory>
#include <tuple>
#include <vector>

#include "autodiff/ops/ops.h"
#include "autodiff/var.h"
#include "base/rng.h"
#include "gtest/gtest.h"
#include "nn/adam.h"
#include "nn/linear.h"
#include "tensor/gemm.h"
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
struct TermOutputs {
  T loss, mean;
  auto Fields() { return std::tie(loss, mean); }
};

// Two regressions of the same inputs, each with its own layer and optimizer; the tape counts
// how often each function was traced or run eagerly.
struct TwoTerms {
  explicit TwoTerms(uint64_t seed) {
    Rng rng(seed);
    for (int i = 0; i < 2; ++i) {
      layers.push_back(std::make_unique<Linear>(8, 3, /*bias=*/true, rng));
      optimizers.push_back(std::make_unique<Adam>(layers[i]->parameters().vars(), AdamOptions{}));
    }
  }
  TermOutputs<Var> Term(int i, const Inputs<Var>& in) {
    ++term_calls;
    const Var y = autodiff::Tanh(layers[i]->Forward(in.x));
    return {autodiff::Mse(y, in.target), autodiff::Mean(y)};
  }
  std::vector<TermOutputs<Var>> Joint(const Inputs<Var>& in) {
    ++joint_calls;
    return {Term(0, in), Term(1, in)};
  }
  TermSteps<Inputs, TermOutputs> MakeSteps(bool shared, bool compiled) {
    return TermSteps<Inputs, TermOutputs>(
        {2, shared}, [this](int i, const Inputs<Var>& in) { return Term(i, in); },
        [this](const Inputs<Var>& in) { return Joint(in); }, compiled);
  }
  std::vector<Adam*> Optimizers() { return {optimizers[0].get(), optimizers[1].get()}; }

  std::vector<std::unique_ptr<Linear>> layers;
  std::vector<std::unique_ptr<Adam>> optimizers;
  int term_calls = 0, joint_calls = 0;
};

struct Mode {
  bool shared, compiled;
  int gemm_threads;
};

// Every mode (side by side on one or two threads, or one joint graph; eager or compiled) gives
// the same outputs by term and the same parameters after each step, bit for bit.
TEST(TermStepsTest, EveryModeGivesTheSameTermsAndSteps) {
  const Mode modes[] = {{false, false, 1}, {false, true, 1}, {false, true, 2},
                        {true, false, 1},  {true, true, 1},  {true, true, 2}};
  Rng data(7);
  std::vector<Inputs<Tensor>> batches;
  for (int step = 0; step < 3; ++step) {
    batches.push_back({tensor::RandomNormal<float>({16, 8}, data),
                       tensor::RandomNormal<float>({16, 3}, data)});
  }
  std::vector<std::vector<float>> reference;  // per step: both losses, both means, weights
  for (const Mode& mode : modes) {
    SCOPED_TRACE(testing::Message() << "shared " << mode.shared << " compiled " << mode.compiled
                                    << " threads " << mode.gemm_threads);
    tensor::SetGemmThreads(mode.gemm_threads);
    TwoTerms model(3);
    TermSteps<Inputs, TermOutputs> steps = model.MakeSteps(mode.shared, mode.compiled);
    std::vector<std::vector<float>> seen;
    for (const Inputs<Tensor>& batch : batches) {
      const std::vector<TermOutputs<Tensor>>& out = steps.Run(batch);
      ASSERT_EQ(out.size(), 2u);
      std::vector<float> values = {out[0].loss[0], out[1].loss[0], out[0].mean[0],
                                   out[1].mean[0]};
      steps.Apply(model.Optimizers());
      for (const auto& layer : model.layers) {
        const std::vector<float> w = layer->weight().value().ToVector();
        values.insert(values.end(), w.begin(), w.end());
      }
      seen.push_back(values);
    }
    // the declared structure decides which function runs
    EXPECT_EQ(model.joint_calls > 0, mode.shared);
    EXPECT_EQ(model.term_calls, mode.compiled ? 2 : 2 * 3);  // compiled: traced once per term
    if (reference.empty()) {
      reference = seen;
      // the terms are distinct and the steps move them
      EXPECT_NE(seen[0][0], seen[0][1]);
      EXPECT_NE(seen[0][4], seen[1][4]);
    } else {
      EXPECT_EQ(seen, reference);
    }
  }
  tensor::SetGemmThreads(1);
}

TEST(TermStepsDeathTest, ApplyNamesAMissingOptimizer) {
  TwoTerms model(3);
  TermSteps<Inputs, TermOutputs> steps = model.MakeSteps(/*shared=*/false, /*compiled=*/true);
  steps.Run({Tensor::Zeros({2, 8}), Tensor::Zeros({2, 3})});
  Adam* const one[] = {model.optimizers[0].get()};
  EXPECT_DEATH(steps.Apply(one), "TermSteps::Apply with 1 optimizers for 2 terms");
}

}  // namespace
}  // namespace ctxrl::nn
