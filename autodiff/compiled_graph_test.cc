#include "autodiff/compiled_graph.h"

#include <vector>

#include "autodiff/ops/ops.h"
#include "base/rng.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tensor/random.h"

namespace ctxrl::autodiff {
namespace {

using tensor::Shape;
using tensor::Tensor;
using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

// a function of (inputs, parameters) exercising broadcasting, a no-grad target path, Detach,
// a parameter used twice, concat/slice, a mask input and a softmax
std::vector<Var> Model(const std::vector<Var>& in, const std::vector<Var>& p) {
  const Var& x = in[0];     // [6, 3]
  const Var& y = in[1];     // [6, 1]
  const Var& mask = in[2];  // [6, 4], 0/1
  Var h = Relu(MatMul(Concat<float>({x, y}, 1), p[0]) + p[1]);  // [6, 4]
  Var target;
  {
    NoGradScope no_grad;  // like a TD target: recomputed every replay, no gradient
    target = Tanh(MatMul(Concat<float>({x, y}, 1), p[0]));
  }
  Var masked = Where(mask.value(), h, Softmax(h * 2.0));
  Var z = MatMul(masked, p[2]) + Sum(Slice(h, 1, 1, 2), 1, true);  // [6, 1]
  Var loss = Mse(z, y) + Mean(Square(h - target)) + Mean(Detach(h) * p[1]);
  return {loss, z};
}

struct ModelData {
  std::vector<Var> params;
  std::vector<Tensor> inputs;
};

ModelData MakeModelData(uint64_t seed) {
  Rng rng(seed);
  ModelData s;
  s.params = {Var::Parameter(tensor::RandomNormal<float>({4, 4}, rng)),
              Var::Parameter(tensor::RandomNormal<float>({4}, rng)),
              Var::Parameter(tensor::RandomNormal<float>({4, 1}, rng))};
  Tensor mask = Tensor::Empty({6, 4});
  tensor::FillBernoulli(mask, rng, 0.5);
  s.inputs = {tensor::RandomNormal<float>({6, 3}, rng), tensor::RandomNormal<float>({6, 1}, rng),
              mask};
  return s;
}

std::vector<Var> Constants(const std::vector<Tensor>& inputs) {
  std::vector<Var> out;
  for (const Tensor& t : inputs) out.push_back(Var::Constant(t.Clone()));
  return out;
}

TEST(CompiledGraphTest, ReplayIsBitIdenticalToEagerAcrossInputsAndUpdates) {
  ModelData s = MakeModelData(1);
  auto graph = CompiledGraph::Trace(
      [&](const std::vector<Var>& in) { return Model(in, s.params); },
      {Shape({6, 3}), Shape({6, 1}), Shape({6, 4})});
  EXPECT_EQ(graph.parameters().size(), 3u);
  for (uint64_t round = 0; round < 4; ++round) {
    ModelData fresh = MakeModelData(100 + round);  // new data every replay
    // eager reference
    for (const Var& p : s.params) p.ZeroGrad();
    std::vector<Var> eager = Model(Constants(fresh.inputs), s.params);
    eager[0].Backward();
    std::vector<Tensor> eager_grads;
    for (const Var& p : s.params) eager_grads.push_back(p.grad().Clone());
    // compiled replay
    ASSERT_OK(graph.Forward(fresh.inputs));
    graph.Backward();
    EXPECT_EQ(graph.output(0).item(), eager[0].value().item()) << round;
    EXPECT_EQ(graph.output(1).ToVector(), eager[1].value().ToVector()) << round;
    for (size_t i = 0; i < s.params.size(); ++i) {
      EXPECT_EQ(s.params[i].grad().ToVector(), eager_grads[i].ToVector()) << round << " " << i;
    }
    // an optimizer-like update between replays is seen by the next one
    s.params[0].value().array() -= 0.01f * s.params[0].grad().array();
  }
}

TEST(CompiledGraphTest, RandomlyComposedGraphsMatchEager) {
  for (uint64_t seed = 0; seed < 20; ++seed) {
    Rng rng(seed);
    std::vector<Var> params = {Var::Parameter(tensor::RandomNormal<float>({4, 4}, rng)),
                               Var::Parameter(tensor::RandomNormal<float>({4}, rng))};
    // a random program: a list of (op, operand a, operand b) over a growing pool
    struct Step { int op, a, b; };
    std::vector<Step> program;
    for (int i = 0; i < 25; ++i) {
      program.push_back({static_cast<int>(rng.UniformInt(9)), static_cast<int>(rng.UniformInt(100)),
                         static_cast<int>(rng.UniformInt(100))});
    }
    auto run = [&](const std::vector<Var>& in) {
      std::vector<Var> pool = {in[0], params[0], MatMul(in[0], params[0])};
      for (const Step& st : program) {
        const Var& a = pool[static_cast<size_t>(st.a) % pool.size()];
        const Var& b = pool[static_cast<size_t>(st.b) % pool.size()];
        switch (st.op) {
          case 0: pool.push_back(a + b); break;
          case 1: pool.push_back(a * b); break;
          case 2: pool.push_back(Tanh(a)); break;
          case 3: pool.push_back(MatMul(a, b) * 0.1); break;
          case 4: pool.push_back(a + params[1]); break;  // broadcast, parameter reused
          case 5: pool.push_back(Softmax(a, 0)); break;
          case 6: pool.push_back(Sigmoid(a) - Sum(b, 1, true)); break;
          case 7: pool.push_back(Transpose(a)); break;
          default: pool.push_back(Exp(Clamp(a, -3, 3))); break;
        }
      }
      Var loss = Mean(pool.back());
      for (const Var& v : pool) loss = loss + Mean(Square(v)) * 0.01;
      return std::vector<Var>{loss};
    };
    const Tensor x = tensor::RandomNormal<float>({4, 4}, rng);
    auto graph = CompiledGraph::Trace(run, {Shape({4, 4})});
    for (const Var& p : params) p.ZeroGrad();
    Var eager = run({Var::Constant(x)})[0];
    eager.Backward();
    const std::vector<float> g0 = params[0].grad().ToVector(), g1 = params[1].grad().ToVector();
    ASSERT_OK(graph.Forward({x}));
    graph.Backward();
    EXPECT_EQ(graph.output(0).item(), eager.value().item()) << seed;
    EXPECT_EQ(params[0].grad().ToVector(), g0) << seed;
    EXPECT_EQ(params[1].grad().ToVector(), g1) << seed;
  }
}

TEST(CompiledGraphTest, ParametersReadOnlyWithoutGradientAreNotTheGraphsAndAreReadFresh) {
  // like a critic loss whose TD target reads the actor and the temperature under NoGradScope:
  // Backward writes the critic's gradient only, and each replay sees the others' new values
  Rng rng(5);
  const Var critic = Var::Parameter(tensor::RandomNormal<float>({3, 1}, rng));
  const Var actor = Var::Parameter(tensor::RandomNormal<float>({3, 1}, rng));
  const Var log_alpha = Var::Parameter(Tensor::Full({1}, 0.5f));
  auto loss_of = [&](const std::vector<Var>& in) {
    Var target;
    {
      NoGradScope no_grad;
      target = MatMul(in[0], actor) * Detach(Exp(log_alpha));  // Detach of an op output
    }
    return std::vector<Var>{Mse(MatMul(in[0], critic), target)};
  };
  auto graph = CompiledGraph::Trace(loss_of, {Shape({4, 3})});
  ASSERT_EQ(graph.parameters().size(), 1u);
  EXPECT_EQ(graph.parameters()[0].node(), critic.node());
  const Tensor x = tensor::RandomNormal<float>({4, 3}, rng);
  actor.value().array() += 1.0f;  // changed after tracing, as optimizer steps do
  log_alpha.value().Fill(-0.25f);
  Tensor actor_grad = Tensor::Full({3, 1}, 7.0f);
  actor.node()->grad = actor_grad;
  ASSERT_OK(graph.Forward({x}));
  graph.Backward();
  critic.ZeroGrad();
  Var eager = loss_of({Var::Constant(x)})[0];
  eager.Backward();
  EXPECT_EQ(graph.output(0).item(), eager.value().item());
  EXPECT_EQ(actor.grad().ToVector(), std::vector<float>(3, 7.0f));  // untouched
}

TEST(CompiledGraphCacheTest, TracesOncePerListOfInputShapes) {
  Rng rng(6);
  const Var w = Var::Parameter(tensor::RandomNormal<float>({3, 2}, rng));
  int traces = 0;
  CompiledGraphCache cache([&](const std::vector<Var>& in) {
    ++traces;
    return std::vector<Var>{Sum(MatMul(in[0], w))};
  });
  const Tensor a = tensor::RandomNormal<float>({4, 3}, rng);
  const Tensor b = tensor::RandomNormal<float>({5, 3}, rng);
  CompiledGraph& for_a = cache.For({a});
  CompiledGraph& for_b = cache.For({b});
  EXPECT_NE(&for_a, &for_b);
  EXPECT_EQ(&cache.For({a}), &for_a);  // not the last one used: found among the others
  EXPECT_EQ(&cache.For({Tensor::Zeros({4, 3})}), &for_a);
  EXPECT_EQ(cache.size(), 2);
  EXPECT_EQ(traces, 2);
  ASSERT_OK(for_b.Forward({b}));
  EXPECT_EQ(for_b.output(0).item(), Sum(MatMul(Var::Constant(b), w)).value().item());
}

TEST(CompiledGraphTest, BuffersWhoseLifetimesDoNotOverlapShareTheArena) {
  // a deep MLP trained through a no-grad target network of the same depth: the target's
  // activations die one layer later, and each gradient once its own rule has run
  Rng rng(9);
  std::vector<Var> weights, target_weights;
  for (int layer = 0; layer < 8; ++layer) {
    weights.push_back(Var::Parameter(tensor::RandomNormal<float>({32, 32}, rng)));
    target_weights.push_back(Var::Constant(tensor::RandomNormal<float>({32, 32}, rng)));
  }
  auto fn = [&](const std::vector<Var>& in) {
    Var target = in[0];
    {
      NoGradScope no_grad;
      for (const Var& w : target_weights) target = Tanh(MatMul(target, w) * 0.2);
    }
    Var h = in[0];
    for (const Var& w : weights) h = Tanh(MatMul(h, w) * 0.2);
    return std::vector<Var>{Mse(h, target), Mean(h)};
  };
  auto graph = CompiledGraph::Trace(fn, {Shape({16, 32})});
  EXPECT_LT(graph.arena_bytes(), graph.unshared_bytes() * 2 / 3)
      << graph.arena_bytes() << " of " << graph.unshared_bytes();
  EXPECT_LT(graph.num_backward_rules(), graph.num_ops());  // no rules for the target, Mean(h)
  for (int round = 0; round < 3; ++round) {
    const Tensor x = tensor::RandomNormal<float>({16, 32}, rng);
    for (const Var& w : weights) w.ZeroGrad();
    std::vector<Var> eager = fn({Var::Constant(x)});
    eager[0].Backward();
    std::vector<std::vector<float>> eager_grads;
    for (const Var& w : weights) eager_grads.push_back(w.grad().ToVector());
    ASSERT_OK(graph.Forward({x}));
    graph.Backward();
    EXPECT_EQ(graph.output(0).item(), eager[0].value().item());
    EXPECT_EQ(graph.output(1).item(), eager[1].value().item());
    for (size_t i = 0; i < weights.size(); ++i) {
      EXPECT_EQ(weights[i].grad().ToVector(), eager_grads[i]) << round << " " << i;
    }
    weights[3].value().array() *= 0.9f;
  }
}

TEST(CompiledGraphTest, AnIntermediateHeldOutsideTheGraphKeepsItsOwnStorage) {
  // an op whose rules read a tensor captured at trace time (against the op-writing rule, but
  // possible): the captured intermediate must not be moved into the arena
  Rng rng(10);
  const Var w = Var::Parameter(tensor::RandomNormal<float>({4, 4}, rng));
  auto fn = [&](const std::vector<Var>& in) {
    const Var h = Tanh(MatMul(in[0], w));
    const Var gated = Where(h.value(), h * 2.0, h);  // captures h's buffer as the condition
    return std::vector<Var>{Sum(Square(gated)) + Sum(Square(MatMul(h, w)))};
  };
  auto graph = CompiledGraph::Trace(fn, {Shape({3, 4})});
  const Tensor x = tensor::RandomNormal<float>({3, 4}, rng);
  w.ZeroGrad();
  const Var eager = fn({Var::Constant(x)})[0];
  eager.Backward();
  const std::vector<float> eager_grad = w.grad().ToVector();
  ASSERT_OK(graph.Forward({x}));
  graph.Backward();
  EXPECT_EQ(graph.output(0).item(), eager.value().item());
  EXPECT_EQ(w.grad().ToVector(), eager_grad);
}

TEST(CompiledGraphTest, FusedElementwiseChainsMatchEagerBitForBit) {
  // 40 rows: blocks of 16, 16 and 8; a bias row, a per-row column and a scalar broadcast into
  // the chains; the chains' values are also read by backward rules and by a later matmul
  Rng rng(11);
  const Var w = Var::Parameter(tensor::RandomNormal<float>({8, 24}, rng));
  const Var bias = Var::Parameter(tensor::RandomNormal<float>({24}, rng));
  const Var w2 = Var::Parameter(tensor::RandomNormal<float>({24, 3}, rng));
  auto fn = [&](const std::vector<Var>& in) {
    const Var h = Tanh(MatMul(in[0], w) + bias);                       // add, tanh
    const Var g = Exp(Clamp(h * in[1] - 0.5, -2.0, 2.0)) / (Square(h) + 1.0);  // column [40, 1]
    const Var out = MatMul(Sigmoid(g) * Relu(h), w2);
    return std::vector<Var>{Mean(Square(out)) + Mean(Log(AddScalar(Abs(g), 1.0)))};
  };
  CompiledGraph::Options fused;
  fused.fuse_elementwise = true;
  auto graph = CompiledGraph::Trace(fn, {Shape({40, 8}), Shape({40, 1})}, fused);
  EXPECT_EQ(CompiledGraph::Trace(fn, {Shape({40, 8}), Shape({40, 1})}).num_fused_groups(), 0);
  EXPECT_GE(graph.num_fused_groups(), 1);
  EXPECT_GE(graph.num_fused_ops(), 8);
  for (int round = 0; round < 3; ++round) {
    const Tensor x = tensor::RandomNormal<float>({40, 8}, rng);
    const Tensor c = tensor::RandomNormal<float>({40, 1}, rng);
    for (const Var& p : {w, bias, w2}) p.ZeroGrad();
    const Var eager = fn({Var::Constant(x), Var::Constant(c)})[0];
    eager.Backward();
    const std::vector<float> gw = w.grad().ToVector(), gb = bias.grad().ToVector();
    ASSERT_OK(graph.Forward({x, c}));
    graph.Backward();
    EXPECT_EQ(graph.output(0).item(), eager.value().item()) << round;
    EXPECT_EQ(w.grad().ToVector(), gw) << round;
    EXPECT_EQ(bias.grad().ToVector(), gb) << round;
    bias.value().array() += 0.1f;
  }
}

TEST(CompiledGraphTest, WrongInputShapesAreAClearError) {
  ModelData s = MakeModelData(2);
  auto graph = CompiledGraph::Trace(
      [&](const std::vector<Var>& in) { return Model(in, s.params); },
      {Shape({6, 3}), Shape({6, 1}), Shape({6, 4})});
  std::vector<Tensor> wrong = s.inputs;
  wrong[0] = Tensor::Zeros({7, 3});
  EXPECT_THAT(graph.Forward(wrong),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("input 0 was traced with shape [6, 3] but given [7, 3]")));
  EXPECT_THAT(graph.Forward({s.inputs[0]}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("3 inputs")));
}

}  // namespace
}  // namespace ctxrl::autodiff
