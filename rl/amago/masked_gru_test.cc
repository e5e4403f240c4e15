#include "rl/amago/masked_gru.h"

#include <vector>

#include "autodiff/compiled_graph.h"
#include "autodiff/gradient_check.h"
#include "autodiff/ops/ops.h"
#include "autodiff/var.h"
#include "base/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nn/gru.h"
#include "tensor/random.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {
namespace {

using autodiff::DVar;
using autodiff::Var;
using autodiff::testing::CheckGradient;
using autodiff::testing::GradientWithin;
using tensor::DTensor;
using tensor::Tensor;

constexpr int64_t kBatch = 3, kTime = 6, kIn = 4, kHidden = 5;

// keep [B, T, 1] from per-sample episode starts (keep = 0 at a start)
Tensor KeepFromStarts(const std::vector<std::vector<int>>& starts) {
  Tensor keep = Tensor::Full({kBatch, kTime, 1}, 1.0f);
  for (int64_t b = 0; b < kBatch; ++b) {
    for (int t : starts[static_cast<size_t>(b)]) keep[b * kTime + t] = 0.0f;
  }
  return keep;
}

TEST(MaskedGruTest, EqualsNnGruWithTheSameResets) {
  Rng rng(1);
  const nn::Gru gru(kIn, kHidden, 2, rng);
  const Tensor x = tensor::RandomNormal<float>({kBatch, kTime, kIn}, rng);
  const Tensor keep = KeepFromStarts({{}, {2}, {1, 4}});
  Tensor reset = Tensor::Empty({kBatch, kTime});
  for (int64_t i = 0; i < reset.size(); ++i) reset[i] = 1.0f - keep[i];
  const Tensor expected = gru.Forward(Var::Constant(x), {}, &reset).sequence.value();
  const Tensor got = MaskedGruForward(gru.weights(), Var::Constant(x), Var::Constant(keep)).value();
  ASSERT_EQ(got.shape(), expected.shape());
  for (int64_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], 1e-6) << i;
}

TEST(MaskedGruTest, HiddenStateIsResetAtAnEpisodeStartInsideTheSequence) {
  Rng rng(2);
  const nn::Gru gru(kIn, kHidden, 2, rng);
  const Tensor x = tensor::RandomNormal<float>({kBatch, kTime, kIn}, rng);
  // sample 1's second episode starts at step 3
  const Tensor keep = KeepFromStarts({{}, {3}, {}});
  const Tensor out = MaskedGruForward(gru.weights(), Var::Constant(x), Var::Constant(keep)).value();
  // the same steps run alone, from a zero state
  const Var tail = autodiff::Slice(Var::Constant(x), 1, 3, kTime - 3);
  const Tensor alone = MaskedGruForward(gru.weights(), tail,
                                        Var::Constant(Tensor::Full({kBatch, kTime - 3, 1}, 1.0f)))
                           .value();
  for (int64_t t = 3; t < kTime; ++t) {
    for (int64_t j = 0; j < kHidden; ++j) {
      EXPECT_NEAR(out[((1 * kTime) + t) * kHidden + j],
                  alone[((1 * (kTime - 3)) + t - 3) * kHidden + j], 1e-6)
          << "step " << t;
    }
  }
  // without the start the earlier steps do reach them (the reset is what cut them off)
  const Tensor carried =
      MaskedGruForward(gru.weights(), Var::Constant(x),
                       Var::Constant(Tensor::Full({kBatch, kTime, 1}, 1.0f)))
          .value();
  double difference = 0.0;
  for (int64_t j = 0; j < kHidden; ++j) {
    difference += std::abs(carried[(kTime + 3) * kHidden + j] - out[(kTime + 3) * kHidden + j]);
  }
  EXPECT_GT(difference, 1e-3);
  // and sample 0, which never resets, is untouched by sample 1's start
  for (int64_t i = 0; i < kTime * kHidden; ++i) EXPECT_EQ(out[i], carried[i]);
}

TEST(MaskedGruTest, ATracedGraphReadsEachBatchsEpisodeStarts) {
  Rng rng(3);
  const nn::Gru gru(kIn, kHidden, 1, rng);
  auto fn = [&](const std::vector<Var>& in) {
    return std::vector<Var>{MaskedGruForward(gru.weights(), in[0], in[1])};
  };
  autodiff::CompiledGraph graph = autodiff::CompiledGraph::Trace(
      fn, {tensor::Shape({kBatch, kTime, kIn}), tensor::Shape({kBatch, kTime, 1})});
  const Tensor x = tensor::RandomNormal<float>({kBatch, kTime, kIn}, rng);
  for (const auto& starts : std::vector<std::vector<std::vector<int>>>{
           {{}, {}, {}}, {{2}, {}, {5}}, {{1, 3}, {4}, {}}}) {
    const Tensor keep = KeepFromStarts(starts);
    ASSERT_TRUE(graph.Forward({x, keep}).ok());
    const Tensor eager = fn({Var::Constant(x), Var::Constant(keep)})[0].value();
    for (int64_t i = 0; i < eager.size(); ++i) ASSERT_EQ(graph.output(0)[i], eager[i]) << i;
  }
}

TEST(MaskedGruTest, GradientMatchesCentralDifferences) {
  Rng rng(4);
  const int64_t b = 2, t = 4, in = 3, hidden = 3;
  std::vector<DTensor> inputs = {tensor::RandomNormal<double>({b, t, in}, rng)};
  for (int layer = 0; layer < 2; ++layer) {
    const int64_t layer_in = layer == 0 ? in : hidden;
    inputs.push_back(tensor::RandomNormal<double>({3 * hidden, layer_in}, rng, 0.0, 0.5));
    inputs.push_back(tensor::RandomNormal<double>({3 * hidden, hidden}, rng, 0.0, 0.5));
    inputs.push_back(tensor::RandomNormal<double>({3 * hidden}, rng, 0.0, 0.5));
    inputs.push_back(tensor::RandomNormal<double>({3 * hidden}, rng, 0.0, 0.5));
  }
  DTensor keep = DTensor::Full({b, t, 1}, 1.0);
  keep[1 * t + 2] = 0.0;  // sample 1 starts an episode at step 2
  EXPECT_THAT(CheckGradient(
                  [&](const std::vector<DVar>& v) {
                    std::vector<nn::GruLayerWeights<double>> layers(2);
                    for (int l = 0; l < 2; ++l) {
                      layers[l] = {v[1 + 4 * l], v[2 + 4 * l], v[3 + 4 * l], v[4 + 4 * l]};
                    }
                    return MaskedGruForward(layers, v[0], DVar::Constant(keep));
                  },
                  inputs),
              GradientWithin(1e-5, 1e-7));
}

}  // namespace
}  // namespace ctxrl::rl::amago
