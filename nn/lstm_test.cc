#include "nn/lstm.h"

#include <cmath>
#include <vector>

#include "autodiff/gradient_check.h"
#include "autodiff/ops/ops.h"
#include "autodiff/ops/shape.h"
#include "base/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nn/internal/lstm_layer.h"
#include "tensor/gemm.h"
#include "tensor/random.h"

namespace ctxrl::nn {
namespace {

using autodiff::DVar;
using autodiff::Var;
using autodiff::testing::CheckGradient;
using autodiff::testing::GradientWithin;
using tensor::DTensor;
using tensor::Tensor;

double Sigmoid(double v) { return 1.0 / (1.0 + std::exp(-v)); }

// One LSTM layer in plain loops, straight from the PyTorch documentation's equations.
// x [batch, time, in] flat; returns the h sequence [batch, time, hidden]; h, c in/out.
std::vector<double> ReferenceLayer(const std::vector<double>& x, int64_t batch, int64_t time,
                                   int64_t in, const Tensor& w_ih, const Tensor& w_hh,
                                   const Tensor& b_ih, const Tensor& b_hh, std::vector<double>& h,
                                   std::vector<double>& c) {
  const int64_t hidden = w_hh.dim(1);
  std::vector<double> seq(static_cast<size_t>(batch * time * hidden));
  for (int64_t b = 0; b < batch; ++b) {
    for (int64_t t = 0; t < time; ++t) {
      std::vector<double> gate(static_cast<size_t>(4 * hidden));
      for (int64_t r = 0; r < 4 * hidden; ++r) {
        double s = double{b_ih[r]} + b_hh[r];
        for (int64_t i = 0; i < in; ++i)
          s += double{w_ih.at(r, i)} * x[static_cast<size_t>((b * time + t) * in + i)];
        for (int64_t j = 0; j < hidden; ++j)
          s += double{w_hh.at(r, j)} * h[static_cast<size_t>(b * hidden + j)];
        gate[static_cast<size_t>(r)] = s;
      }
      for (int64_t j = 0; j < hidden; ++j) {
        const size_t u = static_cast<size_t>(j), k = static_cast<size_t>(b * hidden + j);
        const double ig = Sigmoid(gate[u]), fg = Sigmoid(gate[u + hidden]);
        const double gg = std::tanh(gate[u + 2 * hidden]), og = Sigmoid(gate[u + 3 * hidden]);
        c[k] = fg * c[k] + ig * gg;
        seq[static_cast<size_t>((b * time + t) * hidden + j)] = og * std::tanh(c[k]);
      }
      for (int64_t j = 0; j < hidden; ++j) {
        h[static_cast<size_t>(b * hidden + j)] =
            seq[static_cast<size_t>((b * time + t) * hidden + j)];
      }
    }
  }
  return seq;
}

TEST(LstmTest, TwoLayersMatchALoopReference) {
  Rng rng(1);
  const int64_t batch = 3, time = 4, in = 5, hidden = 6;
  Lstm lstm(in, hidden, 2, rng);
  const Tensor x = tensor::RandomNormal<float>({batch, time, in}, rng);
  const LstmOutput<float> out = lstm.Forward(Var::Constant(x));
  ASSERT_EQ(out.sequence.shape(), tensor::Shape({batch, time, hidden}));
  ASSERT_EQ(out.h.size(), 2u);

  std::vector<double> seq(x.data(), x.data() + x.size());
  std::vector<std::vector<double>> hs, cs;
  int64_t width = in;
  for (const LstmLayerWeights<float>& w : lstm.weights()) {
    std::vector<double> h(static_cast<size_t>(batch * hidden)), c(h.size());
    seq = ReferenceLayer(seq, batch, time, width, w.w_ih.value(), w.w_hh.value(), w.b_ih.value(),
                         w.b_hh.value(), h, c);
    hs.push_back(h);
    cs.push_back(c);
    width = hidden;
  }
  for (int64_t i = 0; i < out.sequence.value().size(); ++i) {
    EXPECT_NEAR(out.sequence.value()[i], seq[static_cast<size_t>(i)], 1e-5);
  }
  for (size_t l = 0; l < 2; ++l) {
    for (int64_t i = 0; i < batch * hidden; ++i) {
      EXPECT_NEAR(out.h[l].value()[i], hs[l][static_cast<size_t>(i)], 1e-5);
      EXPECT_NEAR(out.c[l].value()[i], cs[l][static_cast<size_t>(i)], 1e-5);
    }
  }
}

TEST(LstmTest, ListOfStepsEqualsTheStackedSequenceAndStateCarries) {
  Rng rng(2);
  Lstm lstm(3, 4, 1, rng);
  const Tensor x = tensor::RandomNormal<float>({2, 5, 3}, rng);
  std::vector<Var> steps;
  for (int64_t t = 0; t < 5; ++t) {
    Tensor s = Tensor::Empty({2, 3});
    for (int64_t b = 0; b < 2; ++b)
      for (int64_t i = 0; i < 3; ++i) s.at(b, i) = x[(b * 5 + t) * 3 + i];
    steps.push_back(Var::Constant(s));
  }
  const LstmOutput<float> whole = lstm.Forward(Var::Constant(x));
  const LstmOutput<float> listed = lstm.Forward(steps);
  EXPECT_EQ(whole.h[0].value().ToVector(), listed.h[0].value().ToVector());
  // the first 2 steps, then the last 3 from the carried state, equal all 5 at once
  const LstmOutput<float> first = lstm.Forward({steps[0], steps[1]});
  const LstmOutput<float> rest = lstm.Forward({steps[2], steps[3], steps[4]}, {first.h, first.c});
  for (int64_t i = 0; i < 8; ++i) {
    EXPECT_NEAR(rest.h[0].value()[i], whole.h[0].value()[i], 1e-6);
    EXPECT_NEAR(rest.c[0].value()[i], whole.c[0].value()[i], 1e-6);
  }
}

TEST(LstmTest, InitialisationIsPyTorchsUniformInverseSqrtHidden) {
  Rng rng(3);
  Lstm lstm(10, 16, 2, rng);
  ASSERT_EQ(lstm.parameters().size(), 8);
  EXPECT_EQ(lstm.parameters().entries()[0].name, "weight_ih_l0");
  EXPECT_EQ(lstm.parameters().entries()[7].name, "bias_hh_l1");
  EXPECT_EQ(lstm.weights()[0].w_ih.shape(), tensor::Shape({64, 10}));
  EXPECT_EQ(lstm.weights()[1].w_ih.shape(), tensor::Shape({64, 16}));
  for (const auto& e : lstm.parameters().entries()) {
    EXPECT_LE(e.var.value().array().abs().maxCoeff(), 0.25f) << e.name;  // 1/sqrt(16)
  }
}

TEST(LstmTest, GradientMatchesCentralDifferencesOverSeveralSteps) {
  Rng rng(4);
  const int64_t batch = 2, time = 4, in = 3, hidden = 2;
  std::vector<DTensor> inputs = {tensor::RandomNormal<double>({batch, time, in}, rng)};
  for (int l = 0; l < 2; ++l) {
    inputs.push_back(tensor::RandomNormal<double>({4 * hidden, l == 0 ? in : hidden}, rng));
    inputs.push_back(tensor::RandomNormal<double>({4 * hidden, hidden}, rng));
    inputs.push_back(tensor::RandomNormal<double>({4 * hidden}, rng));
    inputs.push_back(tensor::RandomNormal<double>({4 * hidden}, rng));
  }
  for (int l = 0; l < 4; ++l) inputs.push_back(tensor::RandomNormal<double>({batch, hidden}, rng));
  const auto fn = [](const std::vector<DVar>& v) {
    const std::vector<LstmLayerWeights<double>> layers = {{v[1], v[2], v[3], v[4]},
                                                          {v[5], v[6], v[7], v[8]}};
    const LstmOutput<double> out = LstmForward(layers, v[0], {{v[9], v[10]}, {v[11], v[12]}});
    // the sequence and both final states all carry gradient
    return autodiff::Concat<double>(
        {autodiff::Reshape(out.sequence, {batch, time * hidden}), out.h[0], out.c[1]}, 1);
  };
  EXPECT_THAT(CheckGradient(fn, inputs), GradientWithin(1e-5, 1e-7));
}

TEST(LstmTest, GradientMatchesWithoutBiasesFromZeroState) {
  Rng rng(5);
  const auto fn = [](const std::vector<DVar>& v) {
    const LstmOutput<double> out = LstmForward<double>({{v[1], v[2], DVar(), DVar()}}, v[0]);
    return autodiff::Concat<double>({out.h[0], out.c[0]}, 1);
  };
  for (const int64_t time : {1, 5}) {
    EXPECT_THAT(CheckGradient(fn, {tensor::RandomNormal<double>({3, time, 2}, rng),
                                   tensor::RandomNormal<double>({12, 2}, rng),
                                   tensor::RandomNormal<double>({12, 3}, rng)}),
                GradientWithin(1e-5, 1e-7))
        << time << " steps";
  }
}

// The batch split across two GEMM threads (the time loop runs per half) gives the values and
// gradients of one thread, bit for bit.
TEST(LstmLayerTest, TwoThreadsMatchOne) {
  Rng rng(9);
  const Lstm lstm(5, 16, 1, rng);
  const Var x = Var::Parameter(tensor::RandomNormal<float>({37, 6, 5}, rng));
  const Var h0 = Var::Parameter(tensor::RandomNormal<float>({37, 16}, rng));
  const Var c0 = Var::Parameter(tensor::RandomNormal<float>({37, 16}, rng));
  std::vector<std::vector<float>> results[2];
  for (const int threads : {1, 2}) {
    tensor::SetGemmThreads(threads);
    lstm.parameters().ZeroGrad();
    for (const Var& v : {x, h0, c0}) v.ZeroGrad();
    const LstmOutput<float> out = lstm.Forward(x, {{h0}, {c0}});
    autodiff::Sum(autodiff::Concat<float>({out.h[0], out.c[0]}, 1)).Backward();
    std::vector<std::vector<float>>& r = results[threads - 1];
    r = {out.h[0].value().ToVector(), out.c[0].value().ToVector(), x.grad().ToVector(),
         h0.grad().ToVector(), c0.grad().ToVector()};
    for (const auto& e : lstm.parameters().entries()) r.push_back(e.var.grad().ToVector());
  }
  tensor::SetGemmThreads(1);
  for (size_t i = 0; i < results[0].size(); ++i) {
    ASSERT_EQ(results[0][i].size(), results[1][i].size());
    for (size_t j = 0; j < results[0][i].size(); ++j) {
      ASSERT_EQ(results[1][i][j], results[0][i][j]) << "result " << i << ", element " << j;
    }
  }
}

// Two layers reading one projection: the second to back-propagate adds to a gradient the
// first has written (rather than writing its own in place).
TEST(LstmLayerTest, GradientMatchesWhenTheProjectionHasAnotherConsumer) {
  Rng rng(8);
  const int64_t time = 3, batch = 2, hidden = 2;
  const auto fn = [](const std::vector<DVar>& v) {
    return autodiff::Concat<double>({internal::LstmLayer(v[0], v[1], v[3], v[4]),
                                     internal::LstmLayer(v[0], v[2], DVar(), DVar())},
                                    2);
  };
  EXPECT_THAT(CheckGradient(fn, {tensor::RandomNormal<double>({time, batch, 4 * hidden}, rng),
                                 tensor::RandomNormal<double>({4 * hidden, hidden}, rng),
                                 tensor::RandomNormal<double>({4 * hidden, hidden}, rng),
                                 tensor::RandomNormal<double>({batch, hidden}, rng),
                                 tensor::RandomNormal<double>({batch, hidden}, rng)}),
              GradientWithin(1e-5, 1e-7));
}

TEST(LstmDeathTest, MismatchedInputNamesTheShapes) {
  Rng rng(6);
  Lstm lstm(3, 4, 1, rng);
  EXPECT_DEATH(lstm.Forward(Var::Constant(Tensor::Zeros({2, 5, 7}))), "\\[2, 5, 7\\].*\\[16, 3\\]");
  EXPECT_DEATH(lstm.Forward(Var::Constant(Tensor::Zeros({2, 7}))), "\\[batch, time, features\\]");
}

}  // namespace
}  // namespace ctxrl::nn
