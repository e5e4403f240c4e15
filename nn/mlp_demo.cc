// The quickest look at the engine: fits a 2 → 64 → 64 → 1 MLP to a wavy surface with Adam
// and prints the loss as it learns. bazel run //nn:mlp_demo [-- --steps=N --seed=S]
#include <chrono>
#include <cstdio>
#include <cmath>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "autodiff/ops/ops.h"
#include "base/command_line.h"
#include "base/rng.h"
#include "nn/adam.h"
#include "nn/init.h"
#include "tensor/random.h"

ABSL_FLAG(int, steps, 2000, "Adam steps, >= 1");
ABSL_FLAG(int, seed, 0, "random seed (data and initialisation)");

namespace ctxrl {
namespace {

using autodiff::Var;
using tensor::Tensor;

absl::Status Run() {
  const int steps = absl::GetFlag(FLAGS_steps);
  if (steps < 1) {
    return absl::InvalidArgumentError(absl::StrCat("--steps=", steps, "; expected >= 1"));
  }
  Rng rng(static_cast<uint64_t>(absl::GetFlag(FLAGS_seed)));
  const int64_t n = 240;
  // data: y = sin(3·x0)·cos(2·x1), x ~ U[-1, 1]²
  Tensor x = tensor::RandomUniform<float>({n, 2}, rng, -1, 1);
  Tensor y = Tensor::Empty({n, 1});
  for (int64_t i = 0; i < n; ++i) y[i] = std::sin(3 * x.at(i, 0)) * std::cos(2 * x.at(i, 1));
  // a 2-64-64-1 MLP with PyTorch's default initialisation
  Var w1 = Var::Parameter(nn::UniformFanIn({2, 64}, 2, rng)),
      b1 = Var::Parameter(nn::UniformFanIn({64}, 2, rng));
  Var w2 = Var::Parameter(nn::UniformFanIn({64, 64}, 64, rng)),
      b2 = Var::Parameter(nn::UniformFanIn({64}, 64, rng));
  Var w3 = Var::Parameter(nn::UniformFanIn({64, 1}, 64, rng)),
      b3 = Var::Parameter(nn::UniformFanIn({1}, 64, rng));
  nn::AdamOptions options;
  options.learning_rate = 3e-3;
  nn::Adam adam({w1, b1, w2, b2, w3, b3}, options);
  const Var inputs = Var::Constant(x), targets = Var::Constant(y);
  double variance = 0, mean = 0;
  for (int64_t i = 0; i < n; ++i) mean += y[i] / n;
  for (int64_t i = 0; i < n; ++i) variance += (y[i] - mean) * (y[i] - mean) / n;

  std::printf("%8s  %12s  %8s\n", "step", "mse", "R^2");
  const auto start = std::chrono::steady_clock::now();
  double loss_value = 0;
  for (int step = 1; step <= steps; ++step) {
    adam.ZeroGrad();
    Var h = autodiff::Relu(autodiff::MatMul(inputs, w1) + b1);
    h = autodiff::Relu(autodiff::MatMul(h, w2) + b2);
    Var loss = autodiff::Mse(autodiff::MatMul(h, w3) + b3, targets);
    loss_value = loss.value().item();
    loss.Backward();
    adam.Step();
    if (step == 1 || step % (steps / 10 > 0 ? steps / 10 : 1) == 0) {
      std::printf("%8d  %12.6f  %8.4f\n", step, loss_value, 1 - loss_value / variance);
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("final R^2 %.4f after %d steps, %.0f steps/s\n", 1 - loss_value / variance, steps,
              steps / seconds);
  return absl::OkStatus();
}

}  // namespace
}  // namespace ctxrl

int main(int argc, char** argv) {
  return ctxrl::RunMain(argc, argv, "mlp_demo",
                        "fits a 2-64-64-1 MLP to a wavy surface with Adam and prints the loss as "
                        "it learns; usage: mlp_demo [--steps=2000] [--seed=0]",
                        ctxrl::Run);
}
