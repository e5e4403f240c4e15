// File: nn/hypernetwork.h
//
// Hypernetworks (Ha et al. 2017; hypnettorch's HMLP): an MLP that maps a condition z to the
// weights of another network, one set per sample. DMA*-SH (paper §4.2, docs/methods.md) uses
// z ∈ R⁸ → Linear 64 → ReLU → Linear 64 → ReLU → Linear N, one flat output split, in order,
// into the named tensors of an adapter (nn/adapter.h): W1 [32, 256] row-major (out × in),
// b1 [32], W2 [256, 32], b2 [256]: N = 16 672 numbers per sample. Not chunked, PyTorch init.
//
// The generated weights are plain Vars, so several networks can consume them. DMA*-SH shares
// the forward model's generated weights with the actor and the critics with the gradient
// stopped on their side: pass `weights.Detached()` to them, and only the dynamics loss reaches
// the hypernetwork and the encoder.
//
//   HyperNetwork hnet(/*condition=*/8, AdapterParameterShapes(256, 32), rng);
//   GeneratedWeights<float> w = hnet.Forward(z);      // z [batch, 8]; w.Get("W1") [batch, 32, 256]
//   Var h_fm = ApplyAdapter(h, w);                    // gradients reach hnet
//   Var h_q = ApplyAdapter(h2, w.Detached());         // they do not
//   Var h_fast = ApplyAdapter(h, hnet.Factored(z));   // = h_fm, without forming w (3x faster)
#ifndef CTXRL_NN_HYPERNETWORK_H_
#define CTXRL_NN_HYPERNETWORK_H_

#include <cstdint>
#include <string>
#include <vector>

#include "autodiff/var.h"
#include "base/rng.h"
#include "nn/mlp.h"
#include "nn/parameter_set.h"
#include "tensor/shape.h"

namespace ctxrl::nn {

// The per-sample shape of one generated tensor.
struct GeneratedShape {
  std::string name;
  tensor::Shape shape;  // rank 1 or 2 (the generated tensor is [batch, shape...])
};

// Total numbers per sample.
int64_t NumGenerated(const std::vector<GeneratedShape>& shapes);

// Generated tensors, by name, each [batch, shape...].
template <typename T>
struct GeneratedWeights {
  std::vector<std::string> names;
  std::vector<autodiff::BasicVar<T>> tensors;

  // The tensor called `name`. CHECK-fails listing the names if there is none.
  const autodiff::BasicVar<T>& Get(const std::string& name) const;
  // The same values with no gradient path back to the hypernetwork (for consumers whose
  // losses must not train it).
  GeneratedWeights Detached() const;
};

// The generated tensors before the hypernetwork's output layer is multiplied out:
// G = hidden·weightᵀ + bias, split by `shapes`. A consumer that trains the hypernetwork takes
// this form, so that G [batch, N] need not exist (ApplyAdapter(h, FactoredWeights) computes
// the adapter from it directly, nn/internal/generated_adapter.h); Materialize() forms G for
// consumers that only read it.
template <typename T>
struct FactoredWeights {
  autodiff::BasicVar<T> hidden;  // [batch, m]: the last hidden activation
  LinearWeights<T> output;       // weight [N, m]; bias [N] or undefined
  std::vector<GeneratedShape> shapes;
  // Optional: the same weights already formed as constants for the consumers that only read
  // them (nn::FormAdapterWeights), which ApplyAdapter then reads for the adapter's second
  // layer instead of multiplying it out again. Empty: not formed.
  GeneratedWeights<T> formed;

  // The generated tensors, each [batch, shape...] (HyperNetworkForward's result).
  GeneratedWeights<T> Materialize() const;
};

// Splits flat [batch, NumGenerated(shapes)] into consecutive row-major pieces in the order
// of `shapes`. CHECK-fails naming the shapes if the width does not match.
template <typename T>
GeneratedWeights<T> SplitGenerated(const autodiff::BasicVar<T>& flat,
                                   const std::vector<GeneratedShape>& shapes);

// MlpForward(z, layers, ReLU, no output activation) split by `shapes` (equal to
// SplitGenerated of the flat output, computed block by block without materialising it).
// z: [batch, condition]. REQUIRES: the last layer has NumGenerated(shapes) outputs.
template <typename T>
GeneratedWeights<T> HyperNetworkForward(const autodiff::BasicVar<T>& z,
                                        const std::vector<LinearWeights<T>>& layers,
                                        const std::vector<GeneratedShape>& shapes);
// The same up to the output layer: HyperNetworkFactored(…).Materialize() equals
// HyperNetworkForward(…).
template <typename T>
FactoredWeights<T> HyperNetworkFactored(const autodiff::BasicVar<T>& z,
                                        const std::vector<LinearWeights<T>>& layers,
                                        const std::vector<GeneratedShape>& shapes);

class HyperNetwork {
 public:
  // condition → hidden[0] → … → NumGenerated(targets), ReLU between; parameters as Mlp's
  // ("0.weight", …). REQUIRES: condition > 0, targets non-empty.
  HyperNetwork(int64_t condition, std::vector<GeneratedShape> targets, Rng& rng,
               const std::vector<int64_t>& hidden = {64, 64});

  // z: [batch, condition] -> the generated tensors, each [batch, shape...].
  GeneratedWeights<float> Forward(const autodiff::Var& z) const;
  // The same, not multiplied out (for a consumer that trains the hypernetwork).
  FactoredWeights<float> Factored(const autodiff::Var& z) const;

  const std::vector<GeneratedShape>& targets() const { return targets_; }
  int64_t num_generated() const { return NumGenerated(targets_); }
  const Mlp& mlp() const { return mlp_; }
  const ParameterSet& parameters() const { return mlp_.parameters(); }

 private:
  std::vector<GeneratedShape> targets_;
  Mlp mlp_;
  std::vector<LinearWeights<float>> weights_;
};

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_HYPERNETWORK_H_
