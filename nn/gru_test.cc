#include "nn/gru.h"

#include <cmath>
#include <vector>

#include "autodiff/compiled_graph.h"
#include "autodiff/gradient_check.h"
#include "autodiff/ops/ops.h"
#include "autodiff/ops/shape.h"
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
using tensor::DTensor;
using tensor::Tensor;

double Sigmoid(double v) { return 1.0 / (1.0 + std::exp(-v)); }

// One GRU step of one layer for one sample, from the PyTorch documentation's equations.
std::vector<double> ReferenceStep(const std::vector<double>& x, const std::vector<double>& h,
                                  const GruLayerWeights<float>& w) {
  const int64_t hidden = w.w_hh.dim(1), in = w.w_ih.dim(1);
  auto row = [&](int64_t r, bool input_side) {
    double s = input_side ? w.b_ih.value()[r] : w.b_hh.value()[r];
    if (input_side) {
      for (int64_t i = 0; i < in; ++i)
        s += double{w.w_ih.value().at(r, i)} * x[static_cast<size_t>(i)];
    } else {
      for (int64_t j = 0; j < hidden; ++j)
        s += double{w.w_hh.value().at(r, j)} * h[static_cast<size_t>(j)];
    }
    return s;
  };
  std::vector<double> out(static_cast<size_t>(hidden));
  for (int64_t j = 0; j < hidden; ++j) {
    const double r = Sigmoid(row(j, true) + row(j, false));
    const double z = Sigmoid(row(hidden + j, true) + row(hidden + j, false));
    const double n = std::tanh(row(2 * hidden + j, true) + r * row(2 * hidden + j, false));
    out[static_cast<size_t>(j)] = (1 - z) * n + z * h[static_cast<size_t>(j)];
  }
  return out;
}

TEST(GruTest, TwoLayersWithResetsMatchALoopReference) {
  Rng rng(1);
  const int64_t batch = 3, time = 4, in = 3, hidden = 5;
  Gru gru(in, hidden, 2, rng);
  const Tensor x = tensor::RandomNormal<float>({batch, time, in}, rng);
  std::vector<Var> state = {Var::Constant(tensor::RandomNormal<float>({batch, hidden}, rng)),
                            Var::Constant(tensor::RandomNormal<float>({batch, hidden}, rng))};
  // sample 0 never resets, sample 1 starts a new episode at step 2, sample 2 at steps 0 and 3
  const Tensor reset =
      Tensor::FromVector({batch, time}, std::vector<float>{0, 0, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1});
  const GruOutput<float> out = gru.Forward(Var::Constant(x), state, &reset);
  ASSERT_EQ(out.sequence.shape(), tensor::Shape({batch, time, hidden}));
  for (int64_t b = 0; b < batch; ++b) {
    std::vector<std::vector<double>> h(2);
    for (int l = 0; l < 2; ++l) {
      const Tensor s = state[static_cast<size_t>(l)].value();
      h[static_cast<size_t>(l)].assign(s.data() + b * hidden, s.data() + (b + 1) * hidden);
    }
    for (int64_t t = 0; t < time; ++t) {
      if (reset[b * time + t] != 0) {
        for (auto& layer : h) layer.assign(static_cast<size_t>(hidden), 0.0);
      }
      std::vector<double> input(x.data() + (b * time + t) * in, x.data() + (b * time + t + 1) * in);
      for (int l = 0; l < 2; ++l) {
        h[static_cast<size_t>(l)] =
            ReferenceStep(input, h[static_cast<size_t>(l)], gru.weights()[static_cast<size_t>(l)]);
        input = h[static_cast<size_t>(l)];
      }
      for (int64_t j = 0; j < hidden; ++j) {
        EXPECT_NEAR(out.sequence.value()[(b * time + t) * hidden + j],
                    input[static_cast<size_t>(j)], 1e-5)
            << "sample " << b << " step " << t;
      }
    }
    for (int l = 0; l < 2; ++l) {
      for (int64_t j = 0; j < hidden; ++j) {
        EXPECT_NEAR(out.h[static_cast<size_t>(l)].value()[b * hidden + j],
                    h[static_cast<size_t>(l)][static_cast<size_t>(j)], 1e-5);
      }
    }
  }
}

TEST(GruTest, StepByStepWithCarriedStateEqualsTheSequence) {
  Rng rng(2);
  Gru gru(2, 3, 2, rng);
  const Tensor x = tensor::RandomNormal<float>({2, 3, 2}, rng);
  const Tensor reset = Tensor::FromVector({2, 3}, std::vector<float>{0, 0, 0, 0, 1, 0});
  const GruOutput<float> whole = gru.Forward(Var::Constant(x), {}, &reset);
  std::vector<Var> state;
  for (int64_t t = 0; t < 3; ++t) {
    Tensor xt = Tensor::Empty({2, 2}), done = Tensor::Empty({2});
    for (int64_t b = 0; b < 2; ++b) {
      for (int64_t i = 0; i < 2; ++i) xt.at(b, i) = x[(b * 3 + t) * 2 + i];
      done[b] = reset[b * 3 + t];
    }
    state = gru.Step(Var::Constant(xt), state, &done);
  }
  for (int l = 0; l < 2; ++l) {
    for (int64_t i = 0; i < 6; ++i) {
      EXPECT_NEAR(state[static_cast<size_t>(l)].value()[i],
                  whole.h[static_cast<size_t>(l)].value()[i], 1e-6);
    }
  }
}

TEST(GruTest, GradientMatchesCentralDifferencesOverSeveralStepsWithResets) {
  Rng rng(3);
  const int64_t batch = 2, time = 4, in = 3, hidden = 2;
  std::vector<DTensor> inputs = {tensor::RandomNormal<double>({batch, time, in}, rng)};
  for (int l = 0; l < 2; ++l) {
    inputs.push_back(tensor::RandomNormal<double>({3 * hidden, l == 0 ? in : hidden}, rng));
    inputs.push_back(tensor::RandomNormal<double>({3 * hidden, hidden}, rng));
    inputs.push_back(tensor::RandomNormal<double>({3 * hidden}, rng));
    inputs.push_back(tensor::RandomNormal<double>({3 * hidden}, rng));
  }
  inputs.push_back(tensor::RandomNormal<double>({batch, hidden}, rng));
  inputs.push_back(tensor::RandomNormal<double>({batch, hidden}, rng));
  const DTensor reset =
      DTensor::FromVector({batch, time}, std::vector<double>{0, 0, 1, 0, 0, 0, 0, 0});
  const auto fn = [reset](const std::vector<DVar>& v) {
    const std::vector<GruLayerWeights<double>> layers = {{v[1], v[2], v[3], v[4]},
                                                         {v[5], v[6], v[7], v[8]}};
    const GruOutput<double> out = GruForward(layers, v[0], {v[9], v[10]}, KeepFromReset(reset));
    return autodiff::Concat<double>(
        {autodiff::Reshape(out.sequence, {batch, time * hidden}), out.h[0]}, 1);
  };
  EXPECT_THAT(CheckGradient(fn, inputs), GradientWithin(1e-5, 1e-7));
  // sample 0 resets at step 2: its initial state cannot reach the final states
  const auto final_states = [reset](const std::vector<DVar>& v) {
    const std::vector<GruLayerWeights<double>> layers = {{v[1], v[2], v[3], v[4]},
                                                         {v[5], v[6], v[7], v[8]}};
    const GruOutput<double> out = GruForward(layers, v[0], {v[9], v[10]}, KeepFromReset(reset));
    return autodiff::Concat<double>({out.h[0], out.h[1]}, 1);
  };
  const auto result = CheckGradient(final_states, inputs);
  EXPECT_THAT(result, GradientWithin(1e-5, 1e-7));
  for (int64_t j = 0; j < hidden; ++j) {
    EXPECT_EQ(result.analytic[9][j], 0.0);           // sample 0, layer 0 initial state
    EXPECT_EQ(result.analytic[10][j], 0.0);          // sample 0, layer 1
    EXPECT_NE(result.analytic[9][hidden + j], 0.0);  // sample 1 never resets
  }
}

TEST(GruTest, GradientMatchesFromZeroStateWithoutBiases) {
  Rng rng(4);
  const auto fn = [](const std::vector<DVar>& v) {
    return GruForward<double>({{v[1], v[2], DVar(), DVar()}}, v[0]).sequence;
  };
  EXPECT_THAT(CheckGradient(fn, {tensor::RandomNormal<double>({2, 3, 2}, rng),
                                 tensor::RandomNormal<double>({9, 2}, rng),
                                 tensor::RandomNormal<double>({9, 3}, rng)}),
              GradientWithin(1e-5, 1e-7));
}

TEST(GruDeathTest, BadResetMaskNamesTheShapes) {
  Rng rng(5);
  Gru gru(2, 3, 1, rng);
  const Tensor reset = Tensor::Zeros({2, 5});
  EXPECT_DEATH(gru.Forward(Var::Constant(Tensor::Zeros({2, 4, 2})), {}, &reset),
               "\\[2, 5\\].*\\[2, 4, 2\\]");
}

constexpr int64_t kBatch = 3, kTime = 6, kIn = 4, kHidden = 5;

// The last layer's sequence of GruForward from a zero state with `keep`.
template <typename T>
autodiff::BasicVar<T> SequenceOf(const std::vector<GruLayerWeights<T>>& layers,
                                 const autodiff::BasicVar<T>& x, const autodiff::BasicVar<T>& keep) {
  return GruForward(layers, x, {}, keep).sequence;
}


// keep [B, T, 1] from per-sample episode starts (keep = 0 at a start)
Tensor KeepFromStarts(const std::vector<std::vector<int>>& starts) {
  Tensor keep = Tensor::Full({kBatch, kTime, 1}, 1.0f);
  for (int64_t b = 0; b < kBatch; ++b) {
    for (int t : starts[static_cast<size_t>(b)]) keep[b * kTime + t] = 0.0f;
  }
  return keep;
}

TEST(GruKeepMaskTest, AKeepVarEqualsTheResetTensor) {
  Rng rng(1);
  const Gru gru(kIn, kHidden, 2, rng);
  const Tensor x = tensor::RandomNormal<float>({kBatch, kTime, kIn}, rng);
  const Tensor keep = KeepFromStarts({{}, {2}, {1, 4}});
  Tensor reset = Tensor::Empty({kBatch, kTime});
  for (int64_t i = 0; i < reset.size(); ++i) reset[i] = 1.0f - keep[i];
  const Tensor expected = gru.Forward(Var::Constant(x), {}, &reset).sequence.value();
  const Tensor got = SequenceOf(gru.weights(), Var::Constant(x), Var::Constant(keep)).value();
  ASSERT_EQ(got.shape(), expected.shape());
  for (int64_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], 1e-6) << i;
}

TEST(GruKeepMaskTest, HiddenStateIsResetAtAnEpisodeStartInsideTheSequence) {
  Rng rng(2);
  const Gru gru(kIn, kHidden, 2, rng);
  const Tensor x = tensor::RandomNormal<float>({kBatch, kTime, kIn}, rng);
  // sample 1's second episode starts at step 3
  const Tensor keep = KeepFromStarts({{}, {3}, {}});
  const Tensor out = SequenceOf(gru.weights(), Var::Constant(x), Var::Constant(keep)).value();
  // the same steps run alone, from a zero state
  const Var tail = autodiff::Slice(Var::Constant(x), 1, 3, kTime - 3);
  const Tensor alone = SequenceOf(gru.weights(), tail,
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
      SequenceOf(gru.weights(), Var::Constant(x),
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

TEST(GruKeepMaskTest, ATracedGraphReadsEachBatchsEpisodeStarts) {
  Rng rng(3);
  const Gru gru(kIn, kHidden, 1, rng);
  auto fn = [&](const std::vector<Var>& in) {
    return std::vector<Var>{SequenceOf(gru.weights(), in[0], in[1])};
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

TEST(GruKeepMaskTest, GradientMatchesCentralDifferences) {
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
                    std::vector<GruLayerWeights<double>> layers(2);
                    for (int l = 0; l < 2; ++l) {
                      layers[l] = {v[1 + 4 * l], v[2 + 4 * l], v[3 + 4 * l], v[4 + 4 * l]};
                    }
                    return SequenceOf(layers, v[0], DVar::Constant(keep));
                  },
                  inputs),
              GradientWithin(1e-5, 1e-7));
}

}  // namespace
}  // namespace ctxrl::nn
