// File: nn/adapter.h
//
// The Decision-Adapter block that DA and DMA*-SH insert into a 256-wide trunk (docs/methods.md;
// hypnettorch's mnets.MLP(256 → 32 → 256), no weights of its own):
//   A(h) = W2·ReLU(W1·h + b1) + b2,     h ← ReLU(h + A(h))
// with W1 [32, 256], b1 [32], W2 [256, 32], b2 [256] generated per sample by a hypernetwork
// (nn/hypernetwork.h). Per-sample weights are applied with one batched GEMM per matrix
// (autodiff::BatchedMatMul), never with a loop of matrix-vector products; weights shared by a
// block of rows are applied with one product per block.
#ifndef CTXRL_NN_ADAPTER_H_
#define CTXRL_NN_ADAPTER_H_

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "autodiff/var.h"
#include "nn/hypernetwork.h"

namespace ctxrl::nn {

// The generated tensors an adapter needs, in hypnettorch's order: "W1" [bottleneck, features],
// "b1" [bottleneck], "W2" [features, bottleneck], "b2" [features]. For (256, 32): 16 672.
std::vector<GeneratedShape> AdapterParameterShapes(int64_t features, int64_t bottleneck);

// How W2 is stored: as generated, [f, k] (hypnettorch's layout), or transposed, [k, f], as
// FormAdapterWeights stores it for the consumers that only read it. Transposed, both of their
// products with it read its rows contiguously: the rows sharing a sample's weights (u·W2ᵀ, 8 %
// of a DMA*-SH update as generated, docs/benchmarks_log.md) and a single row (W2·u).
enum class W2Layout { kGenerated, kTransposed };

// A(h) = W2·ReLU(W1·h + b1) + b2 per sample. h [batch, f]; w1 [g, k, f]; b1 [g, k];
// w2 [g, f, k] (or [g, k, f] with W2Layout::kTransposed); b2 [g, f], where g = batch gives
// every row its own weights and a divisor g of batch makes the rows g consecutive blocks of
// batch / g rows that share their block's weights (rows with one context share DA's weights: a
// replay batch is 20 blocks of 12, so 20 sets of weights are generated, not 240). Returns
// [batch, f]. CHECK-fails naming the shapes.
template <typename T>
autodiff::BasicVar<T> AdapterForward(const autodiff::BasicVar<T>& h,
                                     const autodiff::BasicVar<T>& w1,
                                     const autodiff::BasicVar<T>& b1,
                                     const autodiff::BasicVar<T>& w2,
                                     const autodiff::BasicVar<T>& b2,
                                     W2Layout layout = W2Layout::kGenerated);

// The adapter's tensors formed from factored weights, for consumers that only read them: "W1",
// "b1", "W2T" [k, f] (W2 transposed) and "b2", each [batch, shape...]. Equal to
// weights.Materialize() with W2 transposed, up to float rounding. REQUIRES: weights.shapes are
// AdapterParameterShapes (CHECK-fails naming them).
template <typename T>
GeneratedWeights<T> FormAdapterWeights(const FactoredWeights<T>& weights);

// The names of FormAdapterWeights' tensors, in its order.
std::vector<std::string> FormedAdapterNames();

// ReLU(h + A(h)) with A's tensors taken from `weights`: "W1", "b1", "W2", "b2", or "W2T" in place
// of "W2" (FormAdapterWeights). h: [batch, f] -> [batch, f].
template <typename T>
autodiff::BasicVar<T> ApplyAdapter(const autodiff::BasicVar<T>& h,
                                   const GeneratedWeights<T>& weights);

// The same with the weights in factored form (HyperNetwork::Factored): equal to
// ApplyAdapter(h, weights.Materialize()) up to float rounding, gradients included, but the
// per-sample weights are never formed (nn/internal/generated_adapter.h; at the DMA*-SH sizes
// ~3x faster forward and backward). If weights.formed holds FormAdapterWeights' tensors of the
// same weights, the forward reads their "W2T" and "b2" for the second layer. REQUIRES:
// weights.shapes are AdapterParameterShapes(f, k) for h's width f (CHECK-fails naming them).
template <typename T>
autodiff::BasicVar<T> ApplyAdapter(const autodiff::BasicVar<T>& h,
                                   const FactoredWeights<T>& weights);

// The per-sample weights one network's adapter applies: none, formed (for consumers that only
// read them), or factored (for the consumer whose loss trains the hypernetwork).
using AdapterWeights =
    std::variant<std::monostate, GeneratedWeights<float>, FactoredWeights<float>>;

// ReLU(h + A(h)) with whichever form `weights` holds. h: [batch, f] -> [batch, f].
// REQUIRES: `weights` is not empty (CHECK-fails naming h's shape).
autodiff::Var ApplyAdapter(const autodiff::Var& h, const AdapterWeights& weights);

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_ADAPTER_H_
