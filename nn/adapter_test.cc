#include "nn/adapter.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "autodiff/gradient_check.h"
#include "autodiff/ops/ops.h"
#include "base/heap_counter.h"
#include "base/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nn/adam.h"
#include "nn/internal/generated_adapter.h"
#include "nn/loss_step.h"
#include "tensor/random.h"

namespace ctxrl::nn {
namespace {

using autodiff::DVar;
using autodiff::Var;
using tensor::Tensor;

TEST(AdapterTest, ShapesAreHypnettorchsOrderAnd16672ForTheTrunk) {
  const std::vector<GeneratedShape> s = AdapterParameterShapes(256, 32);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].name, "W1");
  EXPECT_EQ(s[0].shape, tensor::Shape({32, 256}));
  EXPECT_EQ(s[3].name, "b2");
  EXPECT_EQ(NumGenerated(s), 16672);
}

TEST(AdapterTest, BatchedAdapterEqualsAPerSampleLoop) {
  Rng rng(1);
  const int64_t batch = 7, f = 256, k = 32;
  const Tensor h = tensor::RandomNormal<float>({batch, f}, rng);
  const Tensor w1 = tensor::RandomNormal<float>({batch, k, f}, rng, 0, 0.1);
  const Tensor b1 = tensor::RandomNormal<float>({batch, k}, rng);
  const Tensor w2 = tensor::RandomNormal<float>({batch, f, k}, rng, 0, 0.2);
  const Tensor b2 = tensor::RandomNormal<float>({batch, f}, rng);
  GeneratedWeights<float> w;
  w.names = {"W1", "b1", "W2", "b2"};
  w.tensors = {Var::Constant(w1), Var::Constant(b1), Var::Constant(w2), Var::Constant(b2)};
  const Tensor y = ApplyAdapter(Var::Constant(h), w).value();
  ASSERT_EQ(y.shape(), tensor::Shape({batch, f}));
  for (int64_t b = 0; b < batch; ++b) {
    // the reference's per-sample application, in double
    std::vector<double> u(static_cast<size_t>(k));
    for (int64_t i = 0; i < k; ++i) {
      double s = b1[b * k + i];
      for (int64_t j = 0; j < f; ++j) s += double{w1[(b * k + i) * f + j]} * h[b * f + j];
      u[static_cast<size_t>(i)] = std::max(s, 0.0);
    }
    for (int64_t j = 0; j < f; ++j) {
      double a = b2[b * f + j];
      for (int64_t i = 0; i < k; ++i)
        a += double{w2[(b * f + j) * k + i]} * u[static_cast<size_t>(i)];
      EXPECT_NEAR(y[b * f + j], std::max(double{h[b * f + j]} + a, 0.0), 1e-4) << b << ", " << j;
    }
  }
}

TEST(AdapterTest, GradientMatchesCentralDifferencesWithPerSampleWeights) {
  Rng rng(2);
  const int64_t batch = 3, f = 4, k = 2;
  const auto fn = [](const std::vector<DVar>& v) {
    return AdapterForward(v[0], v[1], v[2], v[3], v[4]);
  };
  EXPECT_THAT(
      autodiff::testing::CheckGradient(fn, {tensor::RandomNormal<double>({batch, f}, rng),
                                            tensor::RandomNormal<double>({batch, k, f}, rng),
                                            tensor::RandomNormal<double>({batch, k}, rng),
                                            tensor::RandomNormal<double>({batch, f, k}, rng),
                                            tensor::RandomNormal<double>({batch, f}, rng)}),
      autodiff::testing::GradientWithin(1e-6, 1e-8));
}

TEST(AdapterTest, GradientMatchesCentralDifferencesWithWeightsSharedByBlocksOfRows) {
  Rng rng(4);
  const int64_t groups = 2, rows = 3, f = 4, k = 2;  // batch 6 in two blocks of 3
  const auto fn = [](const std::vector<DVar>& v) {
    return AdapterForward(v[0], v[1], v[2], v[3], v[4]);
  };
  EXPECT_THAT(
      autodiff::testing::CheckGradient(fn, {tensor::RandomNormal<double>({groups * rows, f}, rng),
                                            tensor::RandomNormal<double>({groups, k, f}, rng),
                                            tensor::RandomNormal<double>({groups, k}, rng),
                                            tensor::RandomNormal<double>({groups, f, k}, rng),
                                            tensor::RandomNormal<double>({groups, f}, rng)}),
      autodiff::testing::GradientWithin(1e-6, 1e-8));
}

TEST(AdapterTest, BlockSharedWeightsEqualTheSameWeightsRepeatedPerRow) {
  Rng rng(5);
  const int64_t groups = 4, rows = 3, batch = groups * rows, f = 16, k = 4;
  const Tensor h = tensor::RandomNormal<float>({batch, f}, rng);
  const std::vector<Tensor> shared = {tensor::RandomNormal<float>({groups, k, f}, rng),
                                      tensor::RandomNormal<float>({groups, k}, rng),
                                      tensor::RandomNormal<float>({groups, f, k}, rng),
                                      tensor::RandomNormal<float>({groups, f}, rng)};
  // every row's copy of its block's weights
  std::vector<Tensor> repeated;
  for (const Tensor& t : shared) {
    const int64_t per = t.size() / groups;
    std::vector<int64_t> dims(t.shape().dims().begin(), t.shape().dims().end());
    dims[0] = batch;
    Tensor r = Tensor::Empty(tensor::Shape(dims));
    for (int64_t b = 0; b < batch; ++b) {
      for (int64_t j = 0; j < per; ++j) r[b * per + j] = t[(b / rows) * per + j];
    }
    repeated.push_back(r);
  }
  const auto apply = [&](const std::vector<Tensor>& w) {
    return AdapterForward(Var::Constant(h), Var::Constant(w[0]), Var::Constant(w[1]),
                          Var::Constant(w[2]), Var::Constant(w[3]))
        .value();
  };
  const Tensor a = apply(shared), b = apply(repeated);
  for (int64_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-4) << i;
}

// W2 [g, f, k] -> [g, k, f]
Tensor TransposeW2(const Tensor& w2) {
  const int64_t g = w2.dim(0), f = w2.dim(1), k = w2.dim(2);
  Tensor t = Tensor::Empty({g, k, f});
  for (int64_t b = 0; b < g; ++b) {
    for (int64_t j = 0; j < f; ++j) {
      for (int64_t i = 0; i < k; ++i) t[(b * k + i) * f + j] = w2[(b * f + j) * k + i];
    }
  }
  return t;
}

TEST(AdapterTest, W2StoredTransposedIsTheSameAdapterPerSampleAndPerBlock) {
  Rng rng(6);
  const int64_t batch = 12, f = 48, k = 8;
  const Tensor h = tensor::RandomNormal<float>({batch, f}, rng);
  for (const int64_t groups : {batch, int64_t{4}}) {  // per sample; blocks of 3 rows
    const Tensor w1 = tensor::RandomNormal<float>({groups, k, f}, rng, 0, 0.2);
    const Tensor b1 = tensor::RandomNormal<float>({groups, k}, rng);
    const Tensor w2 = tensor::RandomNormal<float>({groups, f, k}, rng, 0, 0.3);
    const Tensor b2 = tensor::RandomNormal<float>({groups, f}, rng);
    const auto apply = [&](const Tensor& w, W2Layout layout) {
      return AdapterForward(Var::Constant(h), Var::Constant(w1), Var::Constant(b1),
                            Var::Constant(w), Var::Constant(b2), layout)
          .value();
    };
    const Tensor a = apply(w2, W2Layout::kGenerated);
    const Tensor b = apply(TransposeW2(w2), W2Layout::kTransposed);
    for (int64_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-5) << groups << ": " << i;
  }
}

TEST(AdapterTest, GradientMatchesCentralDifferencesWithW2StoredTransposed) {
  Rng rng(7);
  const int64_t batch = 6, f = 4, k = 2;
  for (const int64_t groups : {batch, int64_t{2}}) {
    const auto fn = [](const std::vector<DVar>& v) {
      return AdapterForward(v[0], v[1], v[2], v[3], v[4], W2Layout::kTransposed);
    };
    EXPECT_THAT(
        autodiff::testing::CheckGradient(fn, {tensor::RandomNormal<double>({batch, f}, rng),
                                              tensor::RandomNormal<double>({groups, k, f}, rng),
                                              tensor::RandomNormal<double>({groups, k}, rng),
                                              tensor::RandomNormal<double>({groups, k, f}, rng),
                                              tensor::RandomNormal<double>({groups, f}, rng)}),
        autodiff::testing::GradientWithin(1e-6, 1e-8))
        << groups << " groups";
  }
}

TEST(AdapterDeathTest, W2StoredTransposedWithTheGeneratedShapeIsNamed) {
  const Var h = Var::Constant(Tensor::Zeros({2, 4}));
  EXPECT_DEATH(
      AdapterForward(h, Var::Constant(Tensor::Zeros({2, 3, 4})),
                     Var::Constant(Tensor::Zeros({2, 3})), Var::Constant(Tensor::Zeros({2, 4, 3})),
                     Var::Constant(Tensor::Zeros({2, 4})), W2Layout::kTransposed),
      "W2T \\[2, 4, 3\\]");
}

// Random factored weights for an adapter (f, k) on a hidden activation of width m.
template <typename T>
FactoredWeights<T> RandomFactored(int64_t batch, int64_t f, int64_t k, int64_t m, bool bias,
                                  Rng& rng) {
  const std::vector<GeneratedShape> shapes = AdapterParameterShapes(f, k);
  const int64_t n = NumGenerated(shapes);
  FactoredWeights<T> w;
  w.hidden =
      autodiff::BasicVar<T>::Parameter(tensor::RandomUniform<T>({batch, m}, rng, T(0), T(1)));
  w.output.weight = autodiff::BasicVar<T>::Parameter(
      tensor::RandomNormal<T>({n, m}, rng, T(0), T(1) / std::sqrt(T(m * f))));
  if (bias) {
    w.output.bias =
        autodiff::BasicVar<T>::Parameter(tensor::RandomNormal<T>({n}, rng, T(0), T(0.1)));
  }
  w.shapes = shapes;
  return w;
}

// The factored weights with their formed copy attached (FactoredWeights::formed), as the
// dynamics model of DMA*-SH gets them.
template <typename T>
FactoredWeights<T> WithFormed(FactoredWeights<T> w) {
  w.formed = FormAdapterWeights(w).Detached();
  return w;
}

// The factored adapter, the materialised one, the one formed for reading and the factored one
// reading its formed copy forward, with every gradient, on the same weights.
template <typename T>
void ExpectFactoredEqualsMaterialized(int64_t batch, int64_t f, int64_t k, int64_t m, bool bias,
                                      double tolerance) {
  Rng rng(3);
  const FactoredWeights<T> w = RandomFactored<T>(batch, f, k, m, bias, rng);
  const auto h = autodiff::BasicVar<T>::Parameter(tensor::RandomNormal<T>({batch, f}, rng));
  const auto projection = autodiff::BasicVar<T>::Constant(tensor::RandomNormal<T>({batch, f}, rng));
  std::vector<autodiff::BasicVar<T>> inputs = {h, w.hidden, w.output.weight};
  if (bias) inputs.push_back(w.output.bias);
  // 0: materialised; 1: factored; 2: formed for reading, W2 transposed (FormAdapterWeights);
  // 3: factored, with the formed copy
  constexpr int kForms = 4;
  std::vector<tensor::BasicTensor<T>> grads[kForms];
  tensor::BasicTensor<T> outputs[kForms];
  for (int form = 0; form < kForms; ++form) {
    for (const auto& v : inputs) v.ZeroGrad();
    const autodiff::BasicVar<T> y = form == 0   ? ApplyAdapter(h, w.Materialize())
                                    : form == 1 ? ApplyAdapter(h, w)
                                    : form == 2 ? ApplyAdapter(h, FormAdapterWeights(w))
                                                : ApplyAdapter(h, WithFormed(w));
    autodiff::Sum(y * projection).Backward();
    outputs[form] = y.value();
    for (const auto& v : inputs) grads[form].push_back(v.grad().Clone());
  }
  const auto close = [tolerance](const tensor::BasicTensor<T>& a, const tensor::BasicTensor<T>& b) {
    const double scale = std::max(1.0, double{b.array().abs().maxCoeff()});
    return double{(a.array() - b.array()).abs().maxCoeff()} <= tolerance * scale;
  };
  // a non-trivial check: some units are active and some are not
  EXPECT_GT((outputs[0].array() > T(0)).count(), 0);
  EXPECT_GT((outputs[0].array() == T(0)).count(), 0);
  for (int form = 1; form < kForms; ++form) {
    ASSERT_EQ(outputs[form].shape(), tensor::Shape({batch, f}));
    EXPECT_TRUE(close(outputs[form], outputs[0])) << "form " << form;
    for (size_t i = 0; i < inputs.size(); ++i) {
      EXPECT_TRUE(close(grads[form][i], grads[0][i])) << "form " << form << ", input " << i;
    }
  }
  for (size_t i = 0; i < inputs.size(); ++i) {
    EXPECT_GT(double{grads[0][i].array().abs().maxCoeff()}, 0.0) << "gradient of input " << i;
  }
}

TEST(FactoredAdapterTest, EqualsTheMaterialisedAdapterWithGradientsInDouble) {
  ExpectFactoredEqualsMaterialized<double>(5, 12, 3, 7, /*bias=*/true, 1e-12);
  ExpectFactoredEqualsMaterialized<double>(5, 12, 3, 7, /*bias=*/false, 1e-12);
}

TEST(FactoredAdapterTest, EqualsTheMaterialisedAdapterAtDmaShSizesInFloat) {
  ExpectFactoredEqualsMaterialized<float>(24, 256, 32, 64, /*bias=*/true, 1e-4);
}

TEST(FormAdapterWeightsTest, AreTheMaterialisedWeightsWithW2Transposed) {
  Rng rng(8);
  const int64_t batch = 3, f = 10, k = 4, m = 5;
  for (const bool bias : {true, false}) {
    const FactoredWeights<double> w = RandomFactored<double>(batch, f, k, m, bias, rng);
    const GeneratedWeights<double> formed = FormAdapterWeights(w);
    const GeneratedWeights<double> materialized = w.Materialize();
    ASSERT_EQ(formed.names, FormedAdapterNames());
    for (const char* name : {"W1", "b1", "b2"}) {
      EXPECT_EQ(formed.Get(name).value().ToVector(), materialized.Get(name).value().ToVector())
          << name;
    }
    const tensor::DTensor w2t = formed.Get("W2T").value(), w2 = materialized.Get("W2").value();
    ASSERT_EQ(w2t.shape(), tensor::Shape({batch, k, f}));
    for (int64_t b = 0; b < batch; ++b) {
      for (int64_t j = 0; j < f; ++j) {
        for (int64_t i = 0; i < k; ++i) {
          EXPECT_NEAR(w2t[(b * k + i) * f + j], w2[(b * f + j) * k + i], 1e-12)
              << (bias ? "with" : "without") << " bias, W2[" << b << ", " << j << ", " << i << "]";
        }
      }
    }
  }
}

// The op reads the formed copy's second layer forward (so it must be of the same weights): a
// copy formed from other weights changes A(h) but not A's gradients, which its backward takes
// from the factored form alone (the op itself: ApplyAdapter's outer ReLU would mask them by
// the output).
TEST(FactoredAdapterTest, TheForwardReadsTheFormedSecondLayerAndTheBackwardDoesNot) {
  Rng rng(11);
  const int64_t k = 3;
  const FactoredWeights<double> w = RandomFactored<double>(4, 12, k, 5, /*bias=*/true, rng);
  const FactoredWeights<double> other = RandomFactored<double>(4, 12, k, 5, /*bias=*/true, rng);
  const DVar h = DVar::Parameter(tensor::RandomNormal<double>({4, 12}, rng));
  const std::vector<DVar> inputs = {h, w.hidden, w.output.weight, w.output.bias};
  std::vector<tensor::DTensor> outputs, grads;
  for (const FactoredWeights<double>& source : {w, other}) {
    const GeneratedWeights<double> formed = FormAdapterWeights(source).Detached();
    for (const DVar& v : inputs) v.ZeroGrad();
    const DVar a = internal::GeneratedAdapter(h, w.hidden, w.output.weight, w.output.bias, k,
                                              formed.Get("W2T"), formed.Get("b2"));
    autodiff::Sum(a).Backward();
    outputs.push_back(a.value().Clone());
    for (const DVar& v : inputs) grads.push_back(v.grad().Clone());
  }
  EXPECT_NE(outputs[0].ToVector(), outputs[1].ToVector());
  for (size_t i = 0; i < inputs.size(); ++i) {
    EXPECT_EQ(grads[i].ToVector(), grads[inputs.size() + i].ToVector()) << "input " << i;
  }
}

TEST(FactoredAdapterDeathTest, AFormedCopyOfOtherShapesIsNamed) {
  Rng rng(10);
  const FactoredWeights<float> w = RandomFactored<float>(2, 8, 2, 3, /*bias=*/true, rng);
  const Var h = Var::Constant(tensor::RandomNormal<float>({2, 8}, rng));
  FactoredWeights<float> other = RandomFactored<float>(3, 8, 2, 3, /*bias=*/true, rng);
  FactoredWeights<float> mismatched = w;
  mismatched.formed = FormAdapterWeights(other).Detached();
  EXPECT_DEATH(ApplyAdapter(h, mismatched),
               "formed W2ᵀ \\[3, 2, 8\\] and b2 \\[3, 8\\] for input \\[2, 8\\]");
}

TEST(FormAdapterWeightsDeathTest, WeightsOfAnotherLayoutAreNamed) {
  Rng rng(9);
  FactoredWeights<float> w = RandomFactored<float>(2, 8, 2, 3, /*bias=*/false, rng);
  w.shapes = {{"W1", tensor::Shape({2, 8})}, {"b1", tensor::Shape({2})}};
  EXPECT_DEATH(FormAdapterWeights(w),
               "FormAdapterWeights of W1 \\[2, 8\\], b1 \\[2\\]: not an adapter");
}

TEST(FactoredAdapterTest, GradientMatchesCentralDifferences) {
  Rng rng(4);
  const int64_t batch = 3, f = 5, k = 2, m = 4;
  const std::vector<GeneratedShape> shapes = AdapterParameterShapes(f, k);
  const int64_t n = NumGenerated(shapes);
  for (const bool bias : {true, false}) {
    // alone, and reading its formed copy forward (formed from the same inputs, as constants)
    const auto fn = [&shapes, bias](const std::vector<DVar>& v) {
      FactoredWeights<double> w{v[1], {v[2], bias ? v[3] : DVar()}, shapes, /*formed=*/{}};
      return ApplyAdapter(v[0], w) + ApplyAdapter(v[0], WithFormed(w));
    };
    std::vector<tensor::DTensor> inputs = {tensor::RandomNormal<double>({batch, f}, rng),
                                           tensor::RandomUniform<double>({batch, m}, rng, 0, 1),
                                           tensor::RandomNormal<double>({n, m}, rng, 0, 0.5)};
    if (bias) inputs.push_back(tensor::RandomNormal<double>({n}, rng, 0, 0.5));
    EXPECT_THAT(autodiff::testing::CheckGradient(fn, inputs),
                autodiff::testing::GradientWithin(1e-6, 1e-8))
        << (bias ? "with" : "without") << " bias";
  }
}

// The factored adapter in a compiled step (its forward intermediates are private buffers that
// a replay rewrites) trains exactly as it does eagerly.
TEST(FactoredAdapterTest, CompiledStepsAreBitIdenticalToEager) {
  const std::vector<GeneratedShape> shapes = AdapterParameterShapes(16, 4);
  Rng init_a(6), init_b(6);
  const HyperNetwork eager_net(3, shapes, init_a, {8}), compiled_net(3, shapes, init_b, {8});
  Adam eager_adam(eager_net.parameters().vars(), AdamOptions{});
  Adam compiled_adam(compiled_net.parameters().vars(), AdamOptions{});
  auto fn_for = [](const HyperNetwork& net) {
    return [&net](const std::vector<Var>& in) {
      return std::vector<Var>{autodiff::Mse(ApplyAdapter(in[1], net.Factored(in[0])), in[2])};
    };
  };
  LossStep eager(fn_for(eager_net), /*compiled=*/false);
  LossStep compiled(fn_for(compiled_net), /*compiled=*/true);
  Rng data(7);
  double first_loss = 0, last_loss = 0;
  for (int step = 0; step < 20; ++step) {
    const std::vector<Tensor> inputs = {tensor::RandomNormal<float>({6, 3}, data),
                                        tensor::RandomNormal<float>({6, 16}, data),
                                        tensor::RandomUniform<float>({6, 16}, data, 0, 1)};
    const double e = eager.Evaluate(inputs)[0];
    const int64_t allocations_before = HeapAllocations();
    const double c = compiled.Evaluate(inputs)[0];
    compiled.Apply(compiled_adam);
    // once traced, a replay allocates nothing (the op keeps its scratch)
    if (step > 0) {
      EXPECT_EQ(HeapAllocations() - allocations_before, 0) << "step " << step;
    }
    ASSERT_EQ(e, c) << "step " << step;
    eager.Apply(eager_adam);
    for (size_t i = 0; i < eager_net.parameters().entries().size(); ++i) {
      ASSERT_EQ(eager_net.parameters().entries()[i].var.value().ToVector(),
                compiled_net.parameters().entries()[i].var.value().ToVector())
          << "step " << step << ", parameter " << i;
    }
    if (step == 0) first_loss = e;
    last_loss = e;
  }
  EXPECT_LT(last_loss, first_loss);  // it is training
}

TEST(FactoredAdapterDeathTest, WeightsForAnotherNetworkAreNamed) {
  Rng rng(5);
  const FactoredWeights<float> w = RandomFactored<float>(2, 8, 2, 3, true, rng);
  EXPECT_DEATH(ApplyAdapter(Var::Constant(Tensor::Zeros({2, 6})), w),
               "factored weights W1 \\[2, 8\\], b1 \\[2\\], W2 \\[8, 2\\], b2 \\[8\\] are not an "
               "adapter's for input \\[2, 6\\]");
}

TEST(AdapterDeathTest, WeightsForAnotherBatchAreNamed) {
  const Var h = Var::Constant(Tensor::Zeros({2, 4}));
  const Var w1 = Var::Constant(Tensor::Zeros({3, 2, 4}));
  EXPECT_DEATH(AdapterForward(h, w1, w1, w1, w1), "W1 \\[3, 2, 4\\] for input \\[2, 4\\]");
}

}  // namespace
}  // namespace ctxrl::nn
