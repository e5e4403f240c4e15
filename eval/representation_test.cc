#include "eval/representation.h"

#include <cmath>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/status.h"
#include "base/rng.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::eval {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::DoubleNear;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

Eigen::MatrixXd RandomNormal(Eigen::Index rows, Eigen::Index cols, Rng& rng) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = rng.Normal();
  return m;
}

TEST(LinearProbeTest, HandComputedOneDimensionalFit) {
  // z = 0 1 2 3, c = 0 1 1 3: slope S_zc / S_zz = 4.5 / 5, SS_reg = 0.9 * 4.5 = 4.05,
  // SS_tot = 4.75, so R^2 = 4.05 / 4.75 = 81/95. Second output 2z + 1 is exact.
  Eigen::MatrixXd z(4, 1);
  z << 0, 1, 2, 3;
  Eigen::MatrixXd c(4, 2);
  c << 0, 1, 1, 3, 1, 5, 3, 7;
  ASSERT_OK_AND_ASSIGN(LinearProbe probe, LinearProbeR2(z, c));
  EXPECT_THAT(probe.r2_per_output,
              ElementsAre(DoubleNear(81.0 / 95.0, 1e-12), DoubleNear(1.0, 1e-12)));
  EXPECT_NEAR(probe.r2, 88.0 / 95.0, 1e-12);
}

TEST(LinearProbeTest, ExactlyLinearDataGivesOne) {
  Rng rng(1);
  const Eigen::MatrixXd z = RandomNormal(200, 5, rng);
  const Eigen::MatrixXd w = RandomNormal(5, 3, rng);
  Eigen::MatrixXd c = z * w;
  c.rowwise() += Eigen::RowVector3d(1.0, -2.0, 10.0);  // the intercept is fitted too
  ASSERT_OK_AND_ASSIGN(LinearProbe probe, LinearProbeR2(z, c));
  EXPECT_NEAR(probe.r2, 1.0, 1e-10);
}

TEST(LinearProbeTest, RankDeficientZStillFits) {
  Rng rng(2);
  Eigen::MatrixXd z(100, 3);
  z.leftCols(2) = RandomNormal(100, 2, rng);
  z.col(2) = z.col(0) + z.col(1);  // a redundant column
  Eigen::MatrixXd c = z.leftCols(1) * 3.0;
  ASSERT_OK_AND_ASSIGN(LinearProbe probe, LinearProbeR2(z, c));
  EXPECT_NEAR(probe.r2, 1.0, 1e-10);
}

TEST(LinearProbeTest, IndependentNoiseGivesAboutZero) {
  // in-sample R^2 of pure noise is about z_dim / num_samples = 0.002
  Rng rng(3);
  const Eigen::MatrixXd z = RandomNormal(2000, 4, rng);
  const Eigen::MatrixXd c = RandomNormal(2000, 2, rng);
  ASSERT_OK_AND_ASSIGN(LinearProbe probe, LinearProbeR2(z, c));
  EXPECT_GE(probe.r2, 0.0);
  EXPECT_LT(probe.r2, 0.01);
}

TEST(LinearProbeTest, ConstantOutputFollowsScikitLearn) {
  Eigen::MatrixXd z(3, 1);
  z << 0, 1, 2;
  Eigen::MatrixXd c(3, 1);
  c << 4, 4, 4;
  ASSERT_OK_AND_ASSIGN(LinearProbe probe, LinearProbeR2(z, c));
  EXPECT_EQ(probe.r2, 1.0);
}

TEST(LinearProbeTest, RejectsMismatchedOrTooFewSamples) {
  EXPECT_THAT(LinearProbeR2(Eigen::MatrixXd::Zero(5, 2), Eigen::MatrixXd::Zero(4, 1)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("5 samples")));
  EXPECT_THAT(LinearProbeR2(Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(1, 1)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(">= 2 samples")));
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(3, 1);
  bad(1, 0) = std::nan("");
  EXPECT_THAT(LinearProbeR2(bad, Eigen::MatrixXd::Zero(3, 1)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("non-finite")));
}

TEST(KnnAccuracyTest, HandCheckedLine) {
  Eigen::MatrixXd points(6, 1);
  points << 0, 1, 2, 10, 11, 12;
  EXPECT_EQ(KnnAccuracy(points, {0, 0, 0, 1, 1, 1}, 1), 1.0);
  EXPECT_EQ(KnnAccuracy(points, {0, 0, 0, 1, 1, 1}, 2), 1.0);
  // alternating labels: every nearest neighbour has the other label
  EXPECT_EQ(KnnAccuracy(points, {0, 1, 0, 1, 0, 1}, 1), 0.0);
}

// Well-separated Gaussian clusters in 10-D and their labels.
void MakeClusters(int clusters, int per_cluster, Eigen::MatrixXd& points,
                  std::vector<int>& labels) {
  Rng rng(9);
  const Eigen::MatrixXd centres = 10.0 * RandomNormal(clusters, 10, rng);
  points.resize(clusters * per_cluster, 10);
  labels.clear();
  for (int c = 0; c < clusters; ++c) {
    for (int k = 0; k < per_cluster; ++k) {
      const int row = c * per_cluster + k;
      points.row(row) = centres.row(c) + RandomNormal(1, 10, rng);
      labels.push_back(c);
    }
  }
}

TEST(TsneTest, KeepsSeparatedClustersSeparated) {
  Eigen::MatrixXd points;
  std::vector<int> labels;
  MakeClusters(/*clusters=*/5, /*per_cluster=*/80, points, labels);
  ASSERT_EQ(KnnAccuracy(points, labels, 5), 1.0);  // the input is separable
  TsneOptions options;
  options.seed = 4;
  ASSERT_OK_AND_ASSIGN(Eigen::MatrixXd embedding, Tsne(points, options));
  ASSERT_EQ(embedding.rows(), 400);
  ASSERT_EQ(embedding.cols(), 2);
  ASSERT_TRUE(embedding.allFinite());
  EXPECT_GE(KnnAccuracy(embedding, labels, 5), 0.95);
  // the initial embedding has spread out far beyond its 1e-4 scale
  EXPECT_GT(embedding.col(0).maxCoeff() - embedding.col(0).minCoeff(), 1.0);
}

TEST(TsneTest, SameSeedSameEmbedding) {
  Eigen::MatrixXd points;
  std::vector<int> labels;
  MakeClusters(3, 30, points, labels);
  TsneOptions options;
  options.perplexity = 10.0;
  options.iterations = 300;
  options.seed = 1;
  ASSERT_OK_AND_ASSIGN(Eigen::MatrixXd a, Tsne(points, options));
  ASSERT_OK_AND_ASSIGN(Eigen::MatrixXd b, Tsne(points, options));
  EXPECT_EQ(a, b);
  options.seed = 2;
  ASSERT_OK_AND_ASSIGN(Eigen::MatrixXd c, Tsne(points, options));
  EXPECT_NE(a, c);
}

TEST(TsneTest, RejectsPerplexityNotBelowPointCount) {
  EXPECT_THAT(Tsne(Eigen::MatrixXd::Zero(20, 3), TsneOptions{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("perplexity 30")));
  TsneOptions options;
  options.perplexity = 5.0;
  options.exaggeration_iterations = 2000;
  EXPECT_THAT(Tsne(Eigen::MatrixXd::Zero(20, 3), options),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("exaggeration_iterations")));
}

}  // namespace
}  // namespace ctxrl::eval
