#include "nn/mlp.h"

#include <algorithm>
#include <cmath>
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
using autodiff::testing::CheckGradient;
using autodiff::testing::GradientWithin;
using tensor::Tensor;

TEST(MlpTest, NamesLayersInOrderAndCountsParameters) {
  Rng rng(1);
  Mlp mlp({7, 256, 256, 1}, rng);
  ASSERT_EQ(mlp.parameters().size(), 6);
  EXPECT_EQ(mlp.parameters().entries()[0].name, "0.weight");
  EXPECT_EQ(mlp.parameters().entries()[5].name, "2.bias");
  EXPECT_EQ(mlp.parameters().NumElements(), 7 * 256 + 256 + 256 * 256 + 256 + 256 + 1);
  EXPECT_EQ(mlp.in_features(), 7);
  EXPECT_EQ(mlp.out_features(), 1);
}

// y = W2·act(W1·x + b1) + b2, evaluated element by element in double
std::vector<double> ReferenceTwoLayer(const Mlp& mlp, const Tensor& x, double (*act)(double),
                                      double (*out_act)(double)) {
  const Tensor w1 = mlp.layers()[0].weight().value(), b1 = mlp.layers()[0].bias().value();
  const Tensor w2 = mlp.layers()[1].weight().value(), b2 = mlp.layers()[1].bias().value();
  const int64_t n = x.dim(0), in = w1.dim(1), hidden = w1.dim(0), out = w2.dim(0);
  std::vector<double> y;
  for (int64_t r = 0; r < n; ++r) {
    std::vector<double> h(static_cast<size_t>(hidden));
    for (int64_t j = 0; j < hidden; ++j) {
      double s = b1[j];
      for (int64_t i = 0; i < in; ++i) s += double{w1.at(j, i)} * x.at(r, i);
      h[static_cast<size_t>(j)] = act(s);
    }
    for (int64_t o = 0; o < out; ++o) {
      double s = b2[o];
      for (int64_t j = 0; j < hidden; ++j) s += double{w2.at(o, j)} * h[static_cast<size_t>(j)];
      y.push_back(out_act(s));
    }
  }
  return y;
}

double Identity(double v) { return v; }
double ReluRef(double v) { return std::max(v, 0.0); }
double TanhRef(double v) { return std::tanh(v); }
double LeakyRef(double v) { return v > 0 ? v : 0.01 * v; }

TEST(MlpTest, ForwardMatchesAnElementwiseReference) {
  struct Case {
    Activation act, out_act;
    double (*ref)(double);
    double (*out_ref)(double);
  };
  for (const Case& c : {Case{Activation::kRelu, Activation::kNone, ReluRef, Identity},
                        Case{Activation::kTanh, Activation::kTanh, TanhRef, TanhRef},
                        Case{Activation::kLeakyRelu, Activation::kRelu, LeakyRef, ReluRef}}) {
    Rng rng(2);
    Mlp mlp({3, 8, 2}, rng, c.act, c.out_act);
    const Tensor x = tensor::RandomNormal<float>({5, 3}, rng, 0, 2);
    const std::vector<double> expected = ReferenceTwoLayer(mlp, x, c.ref, c.out_ref);
    const Tensor y = mlp.Forward(Var::Constant(x)).value();
    ASSERT_EQ(y.shape(), tensor::Shape({5, 2}));
    for (int64_t i = 0; i < y.size(); ++i)
      EXPECT_NEAR(y[i], expected[static_cast<size_t>(i)], 1e-5);
  }
}

TEST(MlpTest, GradientMatchesCentralDifferencesForEveryActivation) {
  for (Activation act :
       {Activation::kNone, Activation::kRelu, Activation::kTanh, Activation::kLeakyRelu}) {
    Rng rng(3);
    const auto fn = [act](const std::vector<DVar>& v) {
      return MlpForward<double>(v[0], {{v[1], v[2]}, {v[3], v[4]}, {v[5], DVar()}}, act,
                                Activation::kTanh);
    };
    EXPECT_THAT(
        CheckGradient(
            fn,
            {tensor::RandomNormal<double>({4, 3}, rng), tensor::RandomNormal<double>({6, 3}, rng),
             tensor::RandomNormal<double>({6}, rng), tensor::RandomNormal<double>({5, 6}, rng),
             tensor::RandomNormal<double>({5}, rng), tensor::RandomNormal<double>({2, 5}, rng)}),
        GradientWithin(1e-5, 1e-7))
        << "activation " << static_cast<int>(act);
  }
}

TEST(MlpTest, BackwardReachesEveryParameter) {
  Rng rng(4);
  Mlp mlp({3, 4, 4, 2}, rng, Activation::kTanh);
  autodiff::Var loss = mlp.Forward(Var::Constant(tensor::RandomNormal<float>({6, 3}, rng)));
  loss.Backward(Tensor::Full(loss.shape(), 1.0f));
  for (const auto& e : mlp.parameters().entries()) {
    ASSERT_TRUE(e.var.grad().defined()) << e.name;
    EXPECT_GT(e.var.grad().array().abs().maxCoeff(), 0.0f) << e.name;
  }
}

TEST(MlpDeathTest, NeedsAtLeastInputAndOutputSizes) {
  Rng rng(5);
  EXPECT_DEATH(Mlp({4}, rng), "sizes");
}

}  // namespace
}  // namespace ctxrl::nn
