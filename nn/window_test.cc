#include "nn/window.h"

#include <algorithm>
#include <set>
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
using ::testing::ElementsAre;

// token t of sample b holds the value 100·b + t in every feature
Tensor LabelledTokens(int64_t batch, int64_t tokens, int64_t features) {
  Tensor x = Tensor::Empty({batch, tokens, features});
  for (int64_t b = 0; b < batch; ++b)
    for (int64_t t = 0; t < tokens; ++t)
      for (int64_t f = 0; f < features; ++f)
        x[(b * tokens + t) * features + f] = static_cast<float>(100 * b + t);
  return x;
}

TEST(WindowTest, EvenlySpacedIndicesMatchNumpyLinspaceCastToInt) {
  EXPECT_THAT(EvenlySpacedIndices(24, 4), ElementsAre(0, 7, 15, 23));
  const std::vector<int64_t> k128 = EvenlySpacedIndices(128, 25);
  ASSERT_EQ(k128.size(), 25u);
  // numpy.linspace(0, 127, 25).astype(int)
  EXPECT_THAT(std::vector<int64_t>(k128.begin(), k128.begin() + 5), ElementsAre(0, 5, 10, 15, 21));
  EXPECT_EQ(k128[23], 121);
  EXPECT_EQ(k128[24], 127);
  EXPECT_THAT(EvenlySpacedIndices(5, 1), ElementsAre(0));
  EXPECT_THAT(EvenlySpacedIndices(5, 5), ElementsAre(0, 1, 2, 3, 4));
}

TEST(WindowTest, SubsetSizeTruncatesLikePythonInt) {
  EXPECT_EQ(SubsetSize(24, 0.2), 4);
  EXPECT_EQ(SubsetSize(128, 0.2), 25);
  EXPECT_EQ(SubsetSize(3, 0.2), 1);
  EXPECT_EQ(SubsetSize(10, 1.0), 10);
}

TEST(WindowTest, EvenlySpacedTokensPicksThoseTokensForEverySample) {
  const Tensor y = EvenlySpacedTokens(Var::Constant(LabelledTokens(2, 24, 3)), 4).value();
  ASSERT_EQ(y.shape(), tensor::Shape({2, 4, 3}));
  EXPECT_EQ(y[0 * 3], 0.0f);
  EXPECT_EQ(y[1 * 3 + 2], 7.0f);
  EXPECT_EQ(y[7 * 3 + 1], 123.0f);  // sample 1, token 23
}

TEST(WindowTest, ShuffleIsOnePermutationSharedByTheBatch) {
  Rng rng(1);
  const Tensor y = ShuffleTokens(Var::Constant(LabelledTokens(3, 10, 2)), rng).value();
  std::set<float> seen;
  bool moved = false;
  for (int64_t t = 0; t < 10; ++t) {
    const float v = y[t * 2];
    seen.insert(v);
    moved |= v != static_cast<float>(t);
    EXPECT_EQ(y[(1 * 10 + t) * 2], 100 + v);  // same order in sample 1
    EXPECT_EQ(y[(2 * 10 + t) * 2 + 1], 200 + v);
  }
  EXPECT_EQ(seen.size(), 10u);
  EXPECT_TRUE(moved);
}

TEST(WindowTest, RandomSubsetDrawsDistinctTokensPerSample) {
  Rng rng(2);
  const Tensor y = RandomTokenSubset(Var::Constant(LabelledTokens(40, 24, 2)), 4, rng).value();
  ASSERT_EQ(y.shape(), tensor::Shape({40, 4, 2}));
  std::set<std::vector<float>> subsets;
  for (int64_t b = 0; b < 40; ++b) {
    std::vector<float> tokens;
    for (int64_t i = 0; i < 4; ++i) {
      const float v = y[(b * 4 + i) * 2] - 100.0f * b;
      EXPECT_GE(v, 0.0f);
      EXPECT_LT(v, 24.0f);
      EXPECT_EQ(y[(b * 4 + i) * 2 + 1], y[(b * 4 + i) * 2]);  // whole tokens
      tokens.push_back(v);
    }
    std::sort(tokens.begin(), tokens.end());
    EXPECT_EQ(std::unique(tokens.begin(), tokens.end()), tokens.end());
    subsets.insert(tokens);
  }
  EXPECT_GT(subsets.size(), 30u);  // per-sample draws, not one subset for all
}

TEST(WindowTest, InputMaskZeroesWholeSegmentsIndependently) {
  Rng rng(3);
  const std::vector<int64_t> segments = {4, 2, 4};
  const Tensor mask = InputMaskTensor<float>(500, 20, segments, 0.15, rng);
  ASSERT_EQ(mask.shape(), tensor::Shape({500, 20, 10}));
  int64_t zeroed[3] = {0, 0, 0}, all_three = 0;
  for (int64_t token = 0; token < 500 * 20; ++token) {
    const float* m = mask.data() + token * 10;
    const float parts[3] = {m[0], m[4], m[6]};
    for (int j = 1; j < 4; ++j) ASSERT_EQ(m[j], m[0]);
    ASSERT_EQ(m[5], m[4]);
    for (int j = 7; j < 10; ++j) ASSERT_EQ(m[j], m[6]);
    for (int s = 0; s < 3; ++s) zeroed[s] += parts[s] == 0.0f;
    all_three += parts[0] == 0.0f && parts[1] == 0.0f && parts[2] == 0.0f;
  }
  // 10 000 tokens: each part zeroed at ~0.15 (sd 0.0036), all three at ~0.15³
  for (int s = 0; s < 3; ++s) EXPECT_NEAR(zeroed[s] / 10000.0, 0.15, 0.015) << "segment " << s;
  EXPECT_NEAR(all_three / 10000.0, 0.15 * 0.15 * 0.15, 0.002);
}

TEST(WindowTest, RandomInputMaskAppliesTheMaskOnlyInTraining) {
  RandomInputMask masker({2, 1, 2}, 0.5);
  const Var x = Var::Constant(Tensor::Full({3, 4, 5}, 2.0f));
  Rng a(4), b(4);
  const Tensor y = masker.Forward(x, true, a).value();
  const Tensor mask = InputMaskTensor<float>(3, 4, {2, 1, 2}, 0.5, b);
  for (int64_t i = 0; i < y.size(); ++i) EXPECT_EQ(y[i], 2.0f * mask[i]);
  EXPECT_EQ(masker.Forward(x, false, a).value().ToVector(), x.value().ToVector());
}

TEST(WindowTest, GradientsFlowOnlyToSelectedAndUnmaskedTokens) {
  Rng data(5);
  const Rng stream(6);
  const RandomInputMask masker({2, 1}, 0.3);
  EXPECT_THAT(autodiff::testing::CheckGradient(
                  [stream, masker](const std::vector<DVar>& v) {
                    Rng rng = stream;
                    DVar h = masker.Forward(ShuffleTokens(v[0], rng), true, rng);
                    return RandomTokenSubset(h, 3, rng);
                  },
                  {tensor::RandomNormal<double>({2, 5, 3}, data)}),
              autodiff::testing::GradientWithin(1e-6, 1e-8));
  EXPECT_THAT(autodiff::testing::CheckGradient(
                  [](const std::vector<DVar>& v) { return EvenlySpacedTokens(v[0], 2); },
                  {tensor::RandomNormal<double>({2, 5, 3}, data)}),
              autodiff::testing::GradientWithin(1e-6, 1e-8));
}

}  // namespace
}  // namespace ctxrl::nn
