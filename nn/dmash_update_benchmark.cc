// One full DMA*-SH training update built from nn/ pieces, mirroring the PyTorch peer
// /work/shared/bench/dmash_update_bench.py (`peer.sh dmash`) line by line so that the two can
// be compared in the same run: DI sizes (obs 4, act 2), window K 24, batch 240.
//   1. encoder (shuffle, input mask p 0.15, bias-free Linear 32, AvgL1Norm, random 4-token
//      subset, LSTM 32, bias-free Linear 8, SimNorm 4) → hypernetwork (8 → 64 → 64 → 16 672)
//      → dynamics trunk with the adapter; MSE on Δs; Adam on encoder + hypernetwork + model;
//   2. the same generated weights recomputed without gradient drive the critics (twin Q and
//      targets, SAC target with the policy at s'); Adam on both critics;
//   3. every 2nd update, twice: actor step (α·log π − min Q) and α step;
//   4. Polyak (τ 0.005) of the target critics.
// One item = one update; compare items/s with the peer's "ups":
//   taskset -c 1 bazel-bin/nn/dmash_update_benchmark --benchmark_min_time=5
//   taskset -c 1 /work/shared/bench/peer.sh dmash --threads 1 --adapter bmm --seconds 8
// BM_DmashUpdate trains the hypernetwork through the factored weights
// (nn/internal/generated_adapter.h); _Materialized through the formed ones, as the peer does.
// Figures: BENCHMARKS.md.
#include <cmath>
#include <cstring>
#include <vector>

#include "autodiff/ops/ops.h"
#include "base/rng.h"
#include "benchmark/benchmark.h"
#include "nn/adam.h"
#include "nn/adapter.h"
#include "nn/hypernetwork.h"
#include "nn/linear.h"
#include "nn/lstm.h"
#include "nn/normalization.h"
#include "nn/polyak.h"
#include "nn/window.h"
#include "tensor/gemm.h"
#include "tensor/gemm_counters.h"
#include "tensor/random.h"

namespace ctxrl::nn {
namespace {

using autodiff::Var;
using tensor::Tensor;

constexpr int64_t kObs = 4, kAct = 2, kWindow = 24, kBatch = 240, kBuffer = 20000;

struct Encoder {
  explicit Encoder(Rng& rng)
      : embed(2 * kObs + kAct, 32, false, rng),
        lstm(32, 32, 1, rng),
        out(32, 8, false, rng),
        mask({kObs, kAct, kObs}, 0.15) {
    params.Extend("embed", embed.parameters());
    params.Extend("lstm", lstm.parameters());
    params.Extend("out", out.parameters());
  }
  Var Forward(const Var& tokens, Rng& rng) const {
    Var x = mask.Forward(ShuffleTokens(tokens, rng), /*training=*/true, rng);
    x = RandomTokenSubset(AvgL1Norm(embed.Forward(x)), SubsetSize(kWindow, 0.2), rng);
    return SimNorm(out.Forward(lstm.Forward(x).h[0]), 4);
  }
  Linear embed;
  Lstm lstm;
  Linear out;
  RandomInputMask mask;
  ParameterSet params;
};

// Linear → ReLU → Linear → adapter → head, as the peer's Trunk
struct Trunk {
  Trunk(int64_t in, int64_t out, Rng& rng)
      : l1(in, 256, true, rng), l2(256, 256, true, rng), head(256, out, true, rng) {
    params.Extend("l1", l1.parameters());
    params.Extend("l2", l2.parameters());
    params.Extend("head", head.parameters());
  }
  // w: GeneratedWeights, or FactoredWeights for the consumer that trains the hypernetwork
  template <typename Weights>
  Var Forward(const Var& x, const Weights& w) const {
    return head.Forward(ApplyAdapter(l2.Forward(autodiff::Relu(l1.Forward(x))), w));
  }
  Linear l1, l2, head;
  ParameterSet params;
};

Tensor Gather(const Tensor& source, const std::vector<int64_t>& rows) {
  std::vector<int64_t> dims(source.shape().dims().begin(), source.shape().dims().end());
  const int64_t row = source.size() / dims[0];
  dims[0] = static_cast<int64_t>(rows.size());
  Tensor out = Tensor::Empty(tensor::Shape(dims));
  for (size_t i = 0; i < rows.size(); ++i) {
    std::memcpy(out.data() + static_cast<int64_t>(i) * row, source.data() + rows[i] * row,
                static_cast<size_t>(row) * sizeof(float));
  }
  return out;
}

// `factored`: the dynamics model (the hypernetwork's one trained consumer) applies the
// factored weights (the default), else the materialised ones as the peer does.
void DmashUpdate(benchmark::State& state, bool factored) {
  Rng rng(0);
  const Encoder encoder(rng);
  const HyperNetwork hnet(8, AdapterParameterShapes(256, 32), rng);
  const Trunk fm(kObs + kAct, kObs, rng), q1(kObs + kAct, 1, rng), q2(kObs + kAct, 1, rng);
  const Trunk actor(kObs, 2 * kAct, rng), q1t(kObs + kAct, 1, rng), q2t(kObs + kAct, 1, rng);
  CopyParameters(q1.params, q1t.params);
  CopyParameters(q2.params, q2t.params);
  const Var log_alpha = Var::Parameter(Tensor::Zeros({1}));
  ParameterSet fm_params, q_params;
  fm_params.Extend("encoder", encoder.params);
  fm_params.Extend("hnet", hnet.parameters());
  fm_params.Extend("fm", fm.params);
  q_params.Extend("q1", q1.params);
  q_params.Extend("q2", q2.params);
  AdamOptions lr3e4, lr1e3;
  lr1e3.learning_rate = 1e-3;
  Adam opt_fm(fm_params.vars(), lr3e4), opt_q(q_params.vars(), lr1e3);
  Adam opt_pi(actor.params.vars(), lr3e4), opt_a({log_alpha}, lr1e3);
  // a random replay buffer, as the peer's
  const Tensor s_all = tensor::RandomNormal<float>({kBuffer, kObs}, rng);
  const Tensor a_all = tensor::RandomUniform<float>({kBuffer, kAct}, rng, -1, 1);
  const Tensor r_all = tensor::RandomUniform<float>({kBuffer, 1}, rng);
  const Tensor s2_all = tensor::RandomNormal<float>({kBuffer, kObs}, rng);
  const Tensor d_all = Tensor::Zeros({kBuffer, 1});
  Tensor window_all = Tensor::Empty({kBuffer, kWindow, 2 * kObs + kAct});
  {
    const Tensor ws = tensor::RandomNormal<float>({kBuffer * kWindow, kObs}, rng);
    const Tensor wa = tensor::RandomUniform<float>({kBuffer * kWindow, kAct}, rng, -1, 1);
    const Tensor wds = tensor::RandomNormal<float>({kBuffer * kWindow, kObs}, rng, 0, 0.1);
    for (int64_t i = 0; i < kBuffer * kWindow; ++i) {
      float* t = window_all.data() + i * (2 * kObs + kAct);
      for (int64_t j = 0; j < kObs; ++j) t[j] = ws[i * kObs + j];
      for (int64_t j = 0; j < kAct; ++j) t[kObs + j] = wa[i * kAct + j];
      for (int64_t j = 0; j < kObs; ++j) t[kObs + kAct + j] = wds[i * kObs + j];
    }
  }
  const double half_log_two_pi = 0.5 * std::log(2 * M_PI);
  // tanh-Gaussian policy with log_std squashed into [−5, 2] (CleanRL), reparameterised
  const auto policy = [&](const Var& s, const GeneratedWeights<float>& w, Var* log_prob) {
    const std::vector<Var> parts = autodiff::Split(actor.Forward(s, w), 1, {kAct, kAct});
    const Var log_std = 3.5 * (autodiff::Tanh(parts[1]) + 1.0) - 5.0;
    const Var eps = Var::Constant(tensor::RandomNormal<float>({s.dim(0), kAct}, rng));
    const Var u = parts[0] + autodiff::Exp(log_std) * eps;
    const Var y = autodiff::Tanh(u);
    const Var log_n = (-0.5 * autodiff::Square(eps) - log_std) - half_log_two_pi;
    *log_prob = autodiff::Sum(log_n - autodiff::Log(1.0 - autodiff::Square(y) + 1e-6), 1, true);
    return y;
  };
  const auto min_q = [](const Trunk& qa, const Trunk& qb, const Var& x,
                        const GeneratedWeights<float>& w) {
    const Var va = qa.Forward(x, w), vb = qb.Forward(x, w);
    // elementwise minimum: a constant mask selects, the gradient follows the chosen branch
    Tensor mask = Tensor::Empty(va.shape());
    mask.array() = (va.value().array() < vb.value().array()).cast<float>();
    return autodiff::Where(mask, va, vb);
  };
  int64_t step = 0;
  const int64_t flops_before = tensor::GemmFlopsOnThisThread();
  for (auto _ : state) {
    std::vector<int64_t> idx(kBatch);
    for (int64_t& i : idx) i = static_cast<int64_t>(rng.UniformInt(kBuffer));
    const Var s = Var::Constant(Gather(s_all, idx)), a = Var::Constant(Gather(a_all, idx));
    const Var r = Var::Constant(Gather(r_all, idx)), s2 = Var::Constant(Gather(s2_all, idx));
    const Var d = Var::Constant(Gather(d_all, idx));
    const Var window = Var::Constant(Gather(window_all, idx));
    const Var sa = autodiff::Concat<float>({s, a}, 1);
    // 1. dynamics model + encoder + hypernetwork
    {
      // factored: the generated weights are not formed (nn/internal/generated_adapter.h)
      const Var z = encoder.Forward(window, rng);
      const Var prediction =
          factored ? fm.Forward(sa, hnet.Factored(z)) : fm.Forward(sa, hnet.Forward(z));
      const Var fm_loss = autodiff::Mse(prediction, s2 - s);
      opt_fm.ZeroGrad();
      fm_loss.Backward();
      opt_fm.Step();
    }
    // 2. critics with the shared weights, recomputed without gradient
    GeneratedWeights<float> gen;
    Var target;
    {
      autodiff::NoGradScope no_grad;
      gen = hnet.Forward(encoder.Forward(window, rng));
      Var log_prob2;
      const Var a2 = policy(s2, gen, &log_prob2);
      const Var qt = min_q(q1t, q2t, autodiff::Concat<float>({s2, a2}, 1), gen);
      target = r + 0.99 * (1.0 - d) * (qt - autodiff::Exp(log_alpha) * log_prob2);
    }
    const Var q_loss =
        autodiff::Mse(q1.Forward(sa, gen), target) + autodiff::Mse(q2.Forward(sa, gen), target);
    opt_q.ZeroGrad();
    q_loss.Backward();
    opt_q.Step();
    // 3. actor and temperature, twice every 2nd update
    if (step % 2 == 0) {
      for (int k = 0; k < 2; ++k) {
        Var log_prob;
        const Var pi = policy(s, gen, &log_prob);
        const Var alpha = Var::Constant(autodiff::Exp(log_alpha).value());
        const Var pi_loss = autodiff::Mean(alpha * log_prob -
                                           min_q(q1, q2, autodiff::Concat<float>({s, pi}, 1), gen));
        opt_pi.ZeroGrad();
        pi_loss.Backward();
        opt_pi.Step();
        Var log_prob_now;
        {
          autodiff::NoGradScope no_grad;
          policy(s, gen, &log_prob_now);
        }
        const Var a_loss = autodiff::Mean(-autodiff::Exp(log_alpha) *
                                          (Var::Constant(log_prob_now.value()) - kAct));
        opt_a.ZeroGrad();
        a_loss.Backward();
        opt_a.Step();
      }
    }
    // 4. target critics
    PolyakUpdate(q1.params, q1t.params, 0.005);
    PolyakUpdate(q2.params, q2t.params, 0.005);
    ++step;
    benchmark::DoNotOptimize(q_loss.value().data());
  }
  state.SetItemsProcessed(state.iterations());
  tensor::SetGemmCounters(state, flops_before);
}

void BM_DmashUpdate(benchmark::State& state) { DmashUpdate(state, /*factored=*/true); }
BENCHMARK(BM_DmashUpdate)->Unit(benchmark::kMillisecond);

void BM_DmashUpdate_Materialized(benchmark::State& state) {
  DmashUpdate(state, /*factored=*/false);
}
BENCHMARK(BM_DmashUpdate_Materialized)->Unit(benchmark::kMillisecond);

// The same with each large product split across two threads (run with taskset -c 0,1).
void BM_DmashUpdate_TwoThreads(benchmark::State& state) {
  tensor::SetGemmThreads(2);
  DmashUpdate(state, /*factored=*/true);
  tensor::SetGemmThreads(1);
}
BENCHMARK(BM_DmashUpdate_TwoThreads)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace ctxrl::nn
