#include "rl/amago/two_hot.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "autodiff/gradient_check.h"
#include "autodiff/ops/ops.h"
#include "autodiff/var.h"
#include "base/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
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

TEST(TwoHotTest, SymlogAndSymexpAreInverse) {
  for (double x : {-1e5, -37.5, -1.0, -1e-3, 0.0, 2e-3, 0.5, 10.0, 99999.0}) {
    EXPECT_NEAR(Symexp(Symlog(x)), x, 1e-9 * std::max(1.0, std::fabs(x))) << x;
  }
  EXPECT_NEAR(Symlog(std::exp(2.0) - 1.0), 2.0, 1e-12);
  EXPECT_NEAR(Symlog(-(std::exp(3.0) - 1.0)), -3.0, 1e-12);
}

TEST(TwoHotTest, BinsAreEvenlySpacedInSymlogSpace) {
  const TwoHotBins bins(128, -1e5, 1e5);
  ASSERT_EQ(bins.num_bins(), 128);
  EXPECT_NEAR(bins.centres().front(), -Symlog(1e5), 1e-12);
  EXPECT_NEAR(bins.centres().back(), Symlog(1e5), 1e-12);
  EXPECT_NEAR(Symlog(1e5), 11.512935, 1e-6);
  for (int i = 1; i < 128; ++i) {
    EXPECT_NEAR(bins.centres()[i] - bins.centres()[i - 1], 2 * Symlog(1e5) / 127, 1e-9);
  }
}

TEST(TwoHotTest, EncodeThenDecodeIsTheIdentityOnTheSupport) {
  const TwoHotBins bins(128, -1e5, 1e5);
  std::vector<float> label(128);
  std::vector<double> values = {-99999.0, -5000.0, -37.5, -1.0, 0.0, 0.3, 9.99, 123.0, 8.5e4};
  for (double centre : bins.centres()) values.push_back(Symexp(centre));  // on the bins too
  for (double v : values) {
    bins.Encode(v, label.data());
    double total = 0.0;
    int nonzero = 0, first = -1;
    for (int i = 0; i < 128; ++i) {
      EXPECT_GE(label[i], 0.0f);
      total += label[i];
      if (label[i] > 0) {
        if (first < 0) first = i;
        ++nonzero;
        EXPECT_LE(i - first, 1) << "two adjacent bins at most, value " << v;
      }
    }
    EXPECT_NEAR(total, 1.0, 1e-6) << v;
    EXPECT_LE(nonzero, 2) << v;
    EXPECT_NEAR(Symlog(bins.Decode(label.data())), Symlog(v), 1e-5) << v;
  }
}

TEST(TwoHotTest, ValuesBeyondTheSupportGoToTheEdgeBin) {
  const TwoHotBins bins(16, -100, 100);
  std::vector<float> label(16);
  bins.Encode(1e6, label.data());
  EXPECT_EQ(label[15], 1.0f);
  bins.Encode(-1e6, label.data());
  EXPECT_EQ(label[0], 1.0f);
  EXPECT_NEAR(bins.Decode(label.data()), -100.0, 1e-9);
}

TEST(TwoHotTest, ClassificationLossIsMinimisedAtTheTrueValue) {
  const TwoHotBins bins(128, -1e5, 1e5);
  Tensor centres = Tensor::Empty({128});
  for (int i = 0; i < 128; ++i) centres[i] = static_cast<float>(bins.centres()[i]);
  const Var centre_var = Var::Constant(centres);
  for (double target : {-250.0, 0.0, 37.5, 4200.0}) {
    Tensor label = Tensor::Empty({1, 128});
    bins.Encode(target, label.data());
    // gradient descent on the logits alone, from a uniform distribution
    Var logits = Var::Parameter(Tensor::Zeros({1, 128}));
    for (int step = 0; step < 3000; ++step) {
      logits.ZeroGrad();
      autodiff::Sum(TwoHotCrossEntropy(logits, Var::Constant(label))).Backward();
      logits.value().array() -= 2.0f * logits.grad().array();
    }
    const double expectation = TwoHotExpectation(logits, centre_var).value()[0];
    // within 3 % of a bin (0.18 wide in symlog space): the 1e-6 floor on every other bin and the
    // remaining optimisation error
    EXPECT_NEAR(expectation, Symlog(target), 5e-3) << target;
  }
}

TEST(TwoHotTest, AmongPredictedValuesTheLossIsLeastAtTheLabelsOwn) {
  const TwoHotBins bins(128, -1e5, 1e5);
  auto loss = [&](double predicted, const Tensor& label) {
    // the prediction: the two-hot distribution of `predicted`, as logits
    Tensor logits = Tensor::Empty({1, 128});
    bins.Encode(predicted, logits.data());
    for (int i = 0; i < 128; ++i) logits[i] = std::log(std::max(logits[i], 1e-6f));
    return autodiff::Sum(TwoHotCrossEntropy(Var::Constant(logits), Var::Constant(label)))
        .value()[0];
  };
  for (double target : {-250.0, 0.0, 37.5, 4200.0}) {
    Tensor label = Tensor::Empty({1, 128});
    bins.Encode(target, label.data());
    const double at_target = loss(target, label);
    for (double factor : {0.9, 0.97, 0.99, 1.01, 1.03, 1.1}) {
      const double other = target == 0.0 ? factor - 1.0 : target * factor;
      EXPECT_LT(at_target, loss(other, label)) << target << " vs " << other;
    }
  }
}

TEST(TwoHotTest, CrossEntropyBroadcastsOneLabelOverEnsembleMembers) {
  Rng rng(2);
  const Var logits = Var::Constant(tensor::RandomNormal<float>({3, 2, 5}, rng));
  const Var labels = Var::Constant(tensor::RandomUniform<float>({2, 5}, rng));
  const Tensor all = TwoHotCrossEntropy(logits, labels).value();
  ASSERT_EQ(all.shape(), tensor::Shape({3, 2, 1}));
  for (int c = 0; c < 3; ++c) {
    const Var member = autodiff::Reshape(autodiff::Slice(logits, 0, c, 1), {2, 5});
    const Tensor one = TwoHotCrossEntropy(member, labels).value();
    for (int r = 0; r < 2; ++r) EXPECT_FLOAT_EQ(all[c * 2 + r], one[r]);
  }
}

// AMAGO's computation, step by step in double: softmax, clip, renormalise.
std::vector<double> SafeProbabilities(const float* z, int n) {
  double m = z[0], total = 0.0, clipped = 0.0;
  for (int i = 1; i < n; ++i) m = std::max(m, double{z[i]});
  std::vector<double> p(n);
  for (int i = 0; i < n; ++i) total += p[i] = std::exp(z[i] - m);
  for (int i = 0; i < n; ++i) clipped += p[i] = std::clamp(p[i] / total, 1e-6, 0.999);
  for (double& v : p) v /= clipped;
  return p;
}

TEST(TwoHotTest, FusedOpsComputeAmagosSafeProbabilities) {
  Rng rng(4);
  // wide logits so that the clamp is active in some rows
  Tensor logits = tensor::RandomNormal<float>({2, 3, 6}, rng, 0.0, 6.0);
  const Tensor labels = tensor::RandomUniform<float>({3, 6}, rng);  // repeated over axis 0
  const Tensor centres = tensor::RandomNormal<float>({6}, rng);
  const Tensor ce = TwoHotCrossEntropy(Var::Constant(logits), Var::Constant(labels)).value();
  const Tensor e = TwoHotExpectation(Var::Constant(logits), Var::Constant(centres)).value();
  ASSERT_EQ(ce.shape(), tensor::Shape({2, 3, 1}));
  ASSERT_EQ(e.shape(), tensor::Shape({2, 3, 1}));
  for (int r = 0; r < 6; ++r) {
    const std::vector<double> p = SafeProbabilities(logits.data() + r * 6, 6);
    double loss = 0.0, expectation = 0.0;
    for (int i = 0; i < 6; ++i) {
      loss -= labels[(r % 3) * 6 + i] * std::log(p[i]);
      expectation += centres[i] * p[i];
    }
    EXPECT_NEAR(ce[r], loss, 1e-4 * (1 + std::fabs(loss))) << r;
    EXPECT_NEAR(e[r], expectation, 1e-5) << r;
  }
}

TEST(TwoHotTest, GradientsMatchCentralDifferences) {
  Rng rng(3);
  const DTensor labels = tensor::RandomUniform<double>({4, 6}, rng);
  const DTensor centres = tensor::RandomNormal<double>({6}, rng);
  // random logits keep every probability inside (1e-6, 0.999): the clamp is inactive
  const DTensor logits = tensor::RandomNormal<double>({4, 6}, rng);
  EXPECT_THAT(CheckGradient(
                  [&](const std::vector<DVar>& v) {
                    return autodiff::Sum(TwoHotCrossEntropy(v[0], DVar::Constant(labels)));
                  },
                  {logits}),
              GradientWithin(1e-5, 1e-7));
  EXPECT_THAT(CheckGradient(
                  [&](const std::vector<DVar>& v) {
                    return TwoHotExpectation(v[0], DVar::Constant(centres));
                  },
                  {logits}),
              GradientWithin(1e-5, 1e-7));
  // wide logits: some probabilities clamped (no gradient through them), as in training
  const DTensor wide = tensor::RandomNormal<double>({4, 6}, rng, 0.0, 8.0);
  EXPECT_THAT(CheckGradient(
                  [&](const std::vector<DVar>& v) {
                    return TwoHotCrossEntropy(v[0], DVar::Constant(labels));
                  },
                  {wide}),
              GradientWithin(1e-5, 1e-7));
  EXPECT_THAT(CheckGradient(
                  [&](const std::vector<DVar>& v) {
                    return TwoHotExpectation(v[0], DVar::Constant(centres));
                  },
                  {wide}),
              GradientWithin(1e-5, 1e-7));
  // labels repeated over a leading (ensemble) axis
  const DTensor members = tensor::RandomNormal<double>({2, 4, 6}, rng);
  EXPECT_THAT(CheckGradient(
                  [&](const std::vector<DVar>& v) {
                    return TwoHotCrossEntropy(v[0], DVar::Constant(labels));
                  },
                  {members}),
              GradientWithin(1e-5, 1e-7));
  // symexp away from its kink at 0
  DTensor y = tensor::RandomNormal<double>({3, 4}, rng, 0.0, 2.0);
  for (int64_t i = 0; i < y.size(); ++i) y[i] += y[i] > 0 ? 0.1 : -0.1;
  EXPECT_THAT(CheckGradient([](const std::vector<DVar>& v) { return SymexpVar(v[0]); }, {y}),
              GradientWithin(1e-5, 1e-7));
}

TEST(TwoHotTest, SymexpVarMatchesSymexp) {
  const Tensor y = Tensor::FromVector({5}, std::vector<float>{-3.0f, -0.5f, 0.0f, 0.25f, 4.0f});
  const Tensor out = SymexpVar(Var::Constant(y)).value();
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(out[i], Symexp(y[i]), 1e-5 * (1 + std::fabs(out[i])));
}

}  // namespace
}  // namespace ctxrl::rl::amago
