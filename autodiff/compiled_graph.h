// File: autodiff/compiled_graph.h
//
// The compiled ("JIT-style") path, first stage: trace once, replay many times. `Trace` runs a
// function of Vars once, for fixed input shapes, under a TracingScope, and keeps the op graph
// with every op's own forward and backward rule (no second implementation of any gradient).
// `Forward()` then replays the ops in topological order into the buffers allocated at trace
// time, and `Backward()` replays the backward rules into gradient buffers allocated on the
// first call and zeroed in place afterwards. The results are bit-identical to eager mode for
// the same inputs, because the same kernels run in the same order.
//
//   auto graph = CompiledGraph::Trace(
//       [&](const std::vector<Var>& in) {
//         return std::vector<Var>{Mse(net.Forward(in[0]), in[1])};
//       },
//       {Shape({240, 17}), Shape({240, 1})});
//   for (...) {
//     CTXRL_RETURN_IF_ERROR(graph.Forward({x, y}));   // shapes checked
//     graph.Backward();                               // parameters' grads (overwritten)
//     adam.Step();
//   }
//
// Everything that varies between replays must be a graph input: random noise, masks and
// samples are drawn outside and passed in (a constant created inside the traced function is
// frozen at its traced value). Parameters are read in place, so optimizer updates are seen.
//
// Planning, at trace time:
//  - dead code: only ops that some output depends on are replayed, and Backward runs only the
//    rules on a path from output 0 (outputs 1.. are metrics: forward only);
//  - memory: every intermediate value and gradient gets a slice of one arena, and slices whose
//    lifetimes do not overlap share memory. A value lives from its op until the last forward
//    or backward rule that reads it (outputs: for good); a gradient from the first rule that
//    writes it until its own rule has run. That first writer overwrites it (GradSink::
//    full_write: a GEMM with beta 0, a store) or, for rules that only add, zero-fills it.
//    Views (Reshape, rows) alias their root's slice. A buffer still held outside the graph (a
//    tensor captured by an op's closure, say) keeps its own storage, so planning never changes
//    a result.
//  - fusion (Options::fuse_elementwise): consecutive elementwise ops over the same rows (a bias
//    add and its activation, the squashed-Gaussian arithmetic) run block by block — every op on
//    rows [0, 16), then every op on rows [16, 32), ... — so each intermediate block is read
//    back from L1 rather than from L2 or memory. The ops' own forward rules run on row views of
//    their operands; blocks start on cache-line boundaries of the same buffers, so results are
//    bit-identical.
//    Backward rules are not fused.
#ifndef CTXRL_AUTODIFF_COMPILED_GRAPH_H_
#define CTXRL_AUTODIFF_COMPILED_GRAPH_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "autodiff/var.h"
#include "tensor/tensor.h"

namespace ctxrl::autodiff {

template <typename T>
class BasicCompiledGraph {
 public:
  using Function = std::function<std::vector<BasicVar<T>>(const std::vector<BasicVar<T>>&)>;

  struct Options {
    // Fuse chains of elementwise ops (see the file comment). Off by default: where every tensor
    // fits in L2, a block's dispatch costs about what it saves (the measurements:
    // docs/benchmarks_log.md, "Eager and compiled MLP training step").
    bool fuse_elementwise = false;
  };

  // Traces `fn` on inputs of `input_shapes` (zeros). REQUIRES: fn returns at least one Var.
  static BasicCompiledGraph Trace(const Function& fn,
                                  const std::vector<tensor::Shape>& input_shapes,
                                  const Options& options);
  static BasicCompiledGraph Trace(const Function& fn,
                                  const std::vector<tensor::Shape>& input_shapes) {
    return Trace(fn, input_shapes, Options());
  }

  // Copies `inputs` into the graph's input buffers and replays the forward pass.
  // InvalidArgument naming the input and both shapes if the count or a shape differs from the
  // traced ones (the graph is never re-traced silently).
  absl::Status Forward(absl::Span<const tensor::BasicTensor<T>> inputs);
  // Replays the forward pass on the current contents of input(i) (filled in place).
  void Forward();

  // Back-propagates output 0 (REQUIRES: one element) after a Forward(). Parameter gradients
  // are overwritten (zeroed, then accumulated), so no ZeroGrad() is needed between replays.
  void Backward();

  const tensor::BasicTensor<T>& input(int i) const;
  const tensor::BasicTensor<T>& output(int i) const;
  int num_inputs() const { return static_cast<int>(inputs_.size()); }
  int num_outputs() const { return static_cast<int>(outputs_.size()); }
  // The leaves that require a gradient, i.e. the trainable parameters the graph reads.
  std::vector<BasicVar<T>> parameters() const;
  // Ops replayed per Forward(), and backward rules per Backward().
  int num_ops() const { return static_cast<int>(forward_schedule_.size()); }
  int num_backward_rules() const { return static_cast<int>(backward_schedule_.size()); }
  // Bytes of the intermediate values and gradients in the arena, and what they would take
  // without sharing (the sum of their sizes).
  int64_t arena_bytes() const { return arena_bytes_; }
  int64_t unshared_bytes() const { return unshared_bytes_; }
  // Fused groups of elementwise ops, and the ops they hold.
  int num_fused_groups() const {
    int groups = 0;
    for (const ForwardStep& step : forward_program_) groups += step.node == nullptr ? 1 : 0;
    return groups;
  }
  int num_fused_ops() const { return num_fused_ops_; }

  // Rows per block of a fused group (16 rows of 256 floats: 16 KiB, an L1's share).
  static constexpr int64_t kFusionBlockRows = 16;

 private:
  std::vector<std::shared_ptr<Node<T>>> inputs_;
  std::vector<std::shared_ptr<Node<T>>> outputs_;
  std::vector<std::shared_ptr<Node<T>>> forward_schedule_;   // ops, inputs before users
  std::vector<std::shared_ptr<Node<T>>> backward_schedule_;  // ops needing gradients, reversed
  std::vector<std::shared_ptr<Node<T>>> parameters_;
  tensor::BasicTensor<T> arena_;
  int64_t arena_bytes_ = 0;
  int64_t unshared_bytes_ = 0;

  // One op applied to one block of rows of a fused group: its inputs (block views, or whole
  // operands constant across rows) and its output block.
  struct BlockCall {
    Node<T>* node;
    std::vector<std::shared_ptr<Node<T>>> inputs;
    tensor::BasicTensor<T> output;
  };
  // A step of the forward replay: one op, or (node == null) a fused group block by block.
  struct ForwardStep {
    Node<T>* node = nullptr;
    std::vector<BlockCall> blocks;
  };
  std::vector<ForwardStep> forward_program_;
  int num_fused_ops_ = 0;

  void Plan(const Options& options);
  // The fusion group of each op of forward_schedule_ (-1: none); `root` maps views to the node
  // whose buffer they alias.
  std::vector<int> FusionGroups(const std::function<Node<T>*(Node<T>*)>& root) const;
  void BuildForwardProgram(const std::vector<int>& group_of);
};

using CompiledGraph = BasicCompiledGraph<float>;
using DCompiledGraph = BasicCompiledGraph<double>;

extern template class BasicCompiledGraph<float>;
extern template class BasicCompiledGraph<double>;

// The traces of one function, one per list of input shapes: For(inputs) traces on the first
// call with new shapes and returns that graph afterwards (the last one used is tried first).
// Graphs live as long as the cache; references to them stay valid.
class CompiledGraphCache {
 public:
  explicit CompiledGraphCache(CompiledGraph::Function fn) : fn_(std::move(fn)) {}
  CompiledGraph& For(absl::Span<const tensor::Tensor> inputs);
  int size() const { return static_cast<int>(graphs_.size()); }

 private:
  CompiledGraph::Function fn_;
  std::vector<std::unique_ptr<CompiledGraph>> graphs_;
  CompiledGraph* last_ = nullptr;
};

}  // namespace ctxrl::autodiff

#endif  // CTXRL_AUTODIFF_COMPILED_GRAPH_H_
