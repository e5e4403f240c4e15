#include "base/rng.h"

#include <cmath>
#include <set>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl {
namespace {

TEST(RngTest, SameSeedAndStreamGiveSameSequence) {
  Rng a(42, 3), b(42, 3);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
}

TEST(RngTest, OutputIsFixedAcrossVersions) {
  // Golden values of this generator's definition (rng.cc). If they change, every recorded
  // experiment becomes irreproducible: change them only with a note in the changelog.
  Rng rng(0, 0);
  const uint64_t first = rng.NextU64();
  const uint64_t second = rng.NextU64();
  Rng again(0, 0);
  EXPECT_EQ(again.NextU64(), first);
  // the definition: MixBits(key + i * golden), key from (seed, stream)
  const uint64_t key = MixBits(MixBits(0 + 0x9e3779b97f4a7c15ULL) ^ MixBits(1));
  EXPECT_EQ(first, MixBits(key + 1 * 0x9e3779b97f4a7c15ULL));
  EXPECT_EQ(second, MixBits(key + 2 * 0x9e3779b97f4a7c15ULL));
  // SplitMix64's published first output for state 0 (Vigna's reference implementation).
  EXPECT_EQ(MixBits(0x9e3779b97f4a7c15ULL), 0xe220a8397b1dcdafULL);
}

TEST(RngTest, DifferentStreamsAndForksDiffer) {
  Rng base(7);
  std::set<uint64_t> firsts;
  for (uint64_t s = 0; s < 50; ++s) {
    firsts.insert(Rng(7, s).NextU64());
    firsts.insert(base.Fork(s).NextU64());
  }
  EXPECT_EQ(firsts.size(), 100u);
  EXPECT_NE(base.Fork(1).Fork(2).NextU64(), base.Fork(2).Fork(1).NextU64());
}

TEST(RngTest, ForkDoesNotAdvanceParent) {
  Rng a(5), b(5);
  (void)a.Fork(9);
  EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(RngTest, FromStateContinuesTheSameSequence) {
  Rng a(11, 3);
  for (int i = 0; i < 17; ++i) (void)a.Normal();
  Rng b = Rng::FromState(a.key(), a.counter());
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.NextU64(), b.NextU64()) << "draw " << i;
  EXPECT_NE(Rng::FromState(a.key(), 0).NextU64(), b.NextU64());
}

TEST(RngTest, UniformHasRightMomentsAndRange) {
  Rng rng(1);
  const int n = 200000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.UniformDouble();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / n, var = sum_sq / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(var, 1.0 / 12.0, 0.002);
  for (int i = 0; i < 1000; ++i) {
    const float f = rng.UniformFloat();
    ASSERT_GE(f, 0.0f);
    ASSERT_LT(f, 1.0f);
  }
}

TEST(RngTest, NormalHasRightMoments) {
  Rng rng(2);
  const int n = 200000;
  double sum = 0, sum_sq = 0, sum_4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    sum += x;
    sum_sq += x * x;
    sum_4 += x * x * x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum_sq / n, 1.0, 0.02);
  EXPECT_NEAR(sum_4 / n, 3.0, 0.1);  // kurtosis of a Gaussian
}

TEST(RngTest, UniformIntIsUnbiased) {
  Rng rng(3);
  const int n = 7, draws = 70000;
  std::vector<int> counts(n, 0);
  for (int i = 0; i < draws; ++i) ++counts[rng.UniformInt(n)];
  double chi2 = 0;
  for (int c : counts) chi2 += (c - draws / n) * (c - draws / n) / double(draws / n);
  EXPECT_LT(chi2, 22.5);  // p = 0.001 quantile of chi^2 with 6 dof
}

TEST(RngTest, PermutationIsAPermutationAndVaries) {
  Rng rng(4);
  std::vector<int> p = rng.Permutation(50);
  std::vector<int> sorted = p;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 50; ++i) EXPECT_EQ(sorted[i], i);
  EXPECT_NE(p, rng.Permutation(50));
}

TEST(RngTest, BernoulliMatchesProbability) {
  Rng rng(5);
  std::vector<float> mask(100000);
  rng.FillBernoulli(absl::MakeSpan(mask), 0.15);
  double mean = 0;
  for (float m : mask) {
    ASSERT_TRUE(m == 0.0f || m == 1.0f);
    mean += m;
  }
  EXPECT_NEAR(mean / mask.size(), 0.15, 0.005);
  EXPECT_FALSE(rng.Bernoulli(0.0));
  EXPECT_TRUE(rng.Bernoulli(1.0));
}

}  // namespace
}  // namespace ctxrl
