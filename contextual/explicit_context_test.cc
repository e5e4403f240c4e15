#include "contextual/explicit_context.h"

#include <vector>

#include "base/status_matchers.h"
#include "envs/context_sets.h"
#include "gtest/gtest.h"

namespace ctxrl::contextual {
namespace {

// The training contexts of `env` as a [20, 2] tensor.
tensor::Tensor TrainingContexts(const std::string& env,
                                const std::vector<envs::ContextRange>& ranges) {
  const std::vector<envs::Context> set = *envs::MakeContextSet(env, envs::ContextSetKind::kTrain);
  tensor::Tensor out = tensor::Tensor::Empty({20, 2});
  for (int i = 0; i < 20; ++i) {
    const std::vector<double> v = envs::ContextVector(ranges, set[i]);
    out.at(i, 0) = static_cast<float>(v[0]);
    out.at(i, 1) = static_cast<float>(v[1]);
  }
  return out;
}

TEST(ExplicitContextTest, MinMaxMapsTheTrainingRangeOntoMinusOneToOne) {
  ASSERT_OK_AND_ASSIGN(std::vector<envs::ContextRange> ranges, envs::ContextRanges("walker"));
  const ExplicitContext context(ranges, CONTEXT_SCALING_MIN_MAX);
  const tensor::Tensor scaled = context.Scale(TrainingContexts("walker", ranges));
  for (int p = 0; p < 2; ++p) {
    float lo = 10, hi = -10;
    for (int i = 0; i < 20; ++i) {
      lo = std::min(lo, scaled.at(i, p));
      hi = std::max(hi, scaled.at(i, p));
    }
    EXPECT_NEAR(lo, -1.0f, 1e-6) << p;  // the set contains both ends of each range
    EXPECT_NEAR(hi, 1.0f, 1e-6) << p;
  }
  // an eval-out gravity of 19.62 (2 g) lies beyond the training range's +1
  tensor::Tensor out = tensor::Tensor::FromVector({1, 2}, {19.62f, 1.0f});
  EXPECT_GT(context.Scale(out).at(0, 0), 1.5f);
}

TEST(ExplicitContextTest, ListedActionFactorsStayPlusMinusOneAndRawLeavesValuesAlone) {
  ASSERT_OK_AND_ASSIGN(std::vector<envs::ContextRange> ranges, envs::ContextRanges("di"));
  const tensor::Tensor raw = tensor::Tensor::FromVector({2, 2}, {0.5f, -1.0f, 1.5f, 1.0f});
  const tensor::Tensor scaled = ExplicitContext(ranges, CONTEXT_SCALING_MIN_MAX).Scale(raw);
  EXPECT_EQ(scaled.ToVector(), (std::vector<float>{-1.0f, -1.0f, 1.0f, 1.0f}));
  EXPECT_EQ(ExplicitContext(ranges, CONTEXT_SCALING_RAW).Scale(raw).ToVector(), raw.ToVector());
}

TEST(ExplicitContextTest, SharedRowBlocksFindsEqualBlocksOfIdenticalRowsOrKeepsEveryRow) {
  // 3 blocks of 2 identical rows
  const tensor::Tensor blocks =
      tensor::Tensor::FromVector({6, 2}, {1, 2, 1, 2, 3, 4, 3, 4, 1, 2, 1, 2});
  EXPECT_EQ(SharedRowBlocks(blocks).ToVector(), (std::vector<float>{1, 2, 3, 4, 1, 2}));
  // unequal blocks (2 then 1): every row stands alone
  const tensor::Tensor uneven = tensor::Tensor::FromVector({3, 1}, {1, 1, 2});
  EXPECT_EQ(SharedRowBlocks(uneven).shape(), tensor::Shape({3, 1}));
  // all rows the same: one block
  EXPECT_EQ(SharedRowBlocks(tensor::Tensor::Full({4, 2}, 0.5f)).shape(), tensor::Shape({1, 2}));
}

}  // namespace
}  // namespace ctxrl::contextual
