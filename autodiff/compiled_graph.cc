#include "autodiff/compiled_graph.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "absl/strings/str_cat.h"
#include "autodiff/op.h"
#include "base/check.h"

namespace ctxrl::autodiff {
namespace {

// every node the outputs depend on, inputs before users (explicit stack, as in Backward)
template <typename T>
std::vector<std::shared_ptr<Node<T>>> AllNodes(const std::vector<std::shared_ptr<Node<T>>>& roots) {
  std::vector<std::shared_ptr<Node<T>>> order;
  std::unordered_set<Node<T>*> visited;
  std::vector<std::pair<std::shared_ptr<Node<T>>, size_t>> stack;
  for (const auto& root : roots) {
    if (!visited.insert(root.get()).second) continue;
    stack.emplace_back(root, 0);
    while (!stack.empty()) {
      auto& [node, next] = stack.back();
      if (next < node->inputs.size()) {
        const std::shared_ptr<Node<T>>& input = node->inputs[next++];
        if (visited.insert(input.get()).second) stack.emplace_back(input, 0);
        continue;
      }
      order.push_back(node);
      stack.pop_back();
    }
  }
  return order;
}

}  // namespace

template <typename T>
BasicCompiledGraph<T> BasicCompiledGraph<T>::Trace(const Function& fn,
                                                    const std::vector<tensor::Shape>& input_shapes,
                                                    const Options& options) {
  BasicCompiledGraph graph;
  std::vector<BasicVar<T>> inputs;
  for (const tensor::Shape& shape : input_shapes) {
    inputs.push_back(BasicVar<T>::Constant(tensor::BasicTensor<T>::Zeros(shape)));
    graph.inputs_.push_back(inputs.back().shared_node());
  }
  std::vector<BasicVar<T>> outputs;
  {
    TracingScope tracing;
    outputs = fn(inputs);
  }
  CTXRL_CHECK(!outputs.empty()) << "CompiledGraph::Trace: the function returned no outputs";
  for (const BasicVar<T>& out : outputs) graph.outputs_.push_back(out.shared_node());
  outputs.clear();  // the graph's nodes are now held by the graph alone
  const std::vector<std::shared_ptr<Node<T>>> nodes = AllNodes(graph.outputs_);
  for (const auto& node : nodes) {
    if (node->op == nullptr) continue;
    CTXRL_CHECK(node->forward || node->is_view)
        << "op " << node->op->name << " was not traced (created outside the traced function?)";
    graph.forward_schedule_.push_back(node);
  }
  // backward: the rules on a path from output 0 (dead code for the other outputs)
  std::unordered_set<Node<T>*> reached_by_gradient;  // nodes some backward rule writes into
  for (const auto& node : AllNodes(std::vector<std::shared_ptr<Node<T>>>{graph.outputs_[0]})) {
    if (node->op == nullptr || !node->requires_grad) continue;
    graph.backward_schedule_.push_back(node);
    for (const auto& input : node->inputs) reached_by_gradient.insert(input.get());
  }
  std::reverse(graph.backward_schedule_.begin(), graph.backward_schedule_.end());
  // a parameter read only under NoGradScope (a target network's input, say) is not one of this
  // graph's: Backward must leave its gradient alone
  for (const auto& node : nodes) {
    if (node->op == nullptr && node->requires_grad && reached_by_gradient.count(node.get()) > 0) {
      graph.parameters_.push_back(node);
    }
  }
  graph.Plan(options);
  return graph;
}

template <typename T>
void BasicCompiledGraph<T>::Plan(const Options& options) {
  constexpr int64_t kForever = std::numeric_limits<int64_t>::max();
  // the node whose buffer a view aliases (views of views included)
  std::unordered_map<Node<T>*, Node<T>*> root_of;
  auto root = [&](Node<T>* node) {
    auto it = root_of.find(node);
    return it == root_of.end() ? node : it->second;
  };
  for (const auto& node : forward_schedule_) {
    if (node->is_view) root_of[node.get()] = root(node->inputs[0].get());
  }
  // fusion groups: runs of elementwise ops over the same rows, executed block by block
  const std::vector<int> group_of = options.fuse_elementwise
                                        ? FusionGroups(root)
                                        : std::vector<int>(forward_schedule_.size(), -1);
  // forward steps: one per op, or one for a whole group (its ops interleave block by block,
  // so every value a member reads or writes is live throughout); backward rule k is step
  // forward_steps + k
  std::vector<int64_t> step_of(forward_schedule_.size());
  int64_t forward_steps = 0;
  for (size_t i = 0; i < forward_schedule_.size(); ++i) {
    const bool continues = i > 0 && group_of[i] >= 0 && group_of[i] == group_of[i - 1];
    if (!continues && i > 0) ++forward_steps;
    step_of[i] = forward_steps;
  }
  if (!forward_schedule_.empty()) ++forward_steps;
  const int64_t num_forward = forward_steps;
  struct Slot {
    Node<T>* node;
    bool is_grad;
    int64_t start, end, size, offset = 0;
  };
  std::unordered_map<Node<T>*, int64_t> value_end, grad_start;
  auto read_at = [&](Node<T>* node, int64_t step) {
    Node<T>* r = root(node);
    int64_t& end = value_end[r];
    end = std::max(end, step);
  };
  for (size_t i = 0; i < forward_schedule_.size(); ++i) {
    for (const auto& input : forward_schedule_[i]->inputs) read_at(input.get(), step_of[i]);
  }
  for (size_t k = 0; k < backward_schedule_.size(); ++k) {
    const int64_t step = num_forward + static_cast<int64_t>(k);
    Node<T>* node = backward_schedule_[k].get();
    read_at(node, step);  // a rule may read its own output
    for (const auto& input : node->inputs) {
      read_at(input.get(), step);
      if (input->requires_grad && grad_start.count(input.get()) == 0) {
        grad_start[input.get()] = step;
      }
    }
  }
  for (const auto& out : outputs_) value_end[root(out.get())] = kForever;

  // which buffers something outside the graph holds: a node's value is held by the node and by
  // each view aliasing it; more holders (an op's closure, a caller's tensor) pin it
  std::unordered_map<Node<T>*, long> holders;
  for (const auto& node : forward_schedule_) ++holders[root(node.get())];
  std::vector<Slot> slots;
  for (size_t i = 0; i < forward_schedule_.size(); ++i) {
    Node<T>* node = forward_schedule_[i].get();
    if (node->is_view) continue;
    if (node->value.buffer_use_count() != holders[node]) continue;  // pinned: keeps its storage
    const int64_t start = step_of[i];
    const int64_t end = value_end.count(node) ? std::max(value_end[node], start) : start;
    slots.push_back({node, false, start, end, node->value.size()});
  }
  Node<T>* const output0 = outputs_[0].get();
  for (size_t k = 0; k < backward_schedule_.size(); ++k) {
    Node<T>* node = backward_schedule_[k].get();
    const int64_t own_rule = num_forward + static_cast<int64_t>(k);
    // output 0's gradient is seeded before the first rule; the others start at their first writer
    const int64_t start = node == output0 ? num_forward : grad_start.at(node);
    slots.push_back({node, true, start, own_rule, node->value.size()});
  }

  // first fit, in order of start: the lowest offset clear of every slot still alive
  constexpr int64_t kAlign = 64 / static_cast<int64_t>(sizeof(T));  // cache-line offsets
  auto rounded = [](int64_t n) { return (n + kAlign - 1) / kAlign * kAlign; };
  std::stable_sort(slots.begin(), slots.end(),
                   [](const Slot& a, const Slot& b) { return a.start < b.start; });
  int64_t total = 0;
  std::vector<const Slot*> placed;
  for (Slot& slot : slots) {
    std::vector<const Slot*> live;
    for (const Slot* other : placed) {
      if (other->end >= slot.start) live.push_back(other);
    }
    std::sort(live.begin(), live.end(),
              [](const Slot* a, const Slot* b) { return a->offset < b->offset; });
    int64_t offset = 0;
    for (const Slot* other : live) {
      if (offset + slot.size <= other->offset) break;
      offset = std::max(offset, rounded(other->offset + other->size));
    }
    slot.offset = offset;
    total = std::max(total, rounded(offset + slot.size));
    unshared_bytes_ += slot.size * static_cast<int64_t>(sizeof(T));
    placed.push_back(&slot);
  }
  arena_bytes_ = total * static_cast<int64_t>(sizeof(T));

  // point the nodes at their slices; views are re-made over their root's new storage
  struct ViewPlacement {
    Node<T>* node;
    Node<T>* root;
    int64_t offset;  // elements from the root's first element
  };
  std::vector<ViewPlacement> views;
  for (const auto& node : forward_schedule_) {
    if (!node->is_view) continue;
    Node<T>* r = root(node.get());
    views.push_back({node.get(), r, static_cast<int64_t>(node->value.data() - r->value.data())});
  }
  arena_ = tensor::BasicTensor<T>::Zeros({std::max<int64_t>(total, 1)});
  auto slice = [&](int64_t offset, const tensor::Shape& shape) {
    return arena_.Rows(offset, shape.num_elements()).Reshape(shape);
  };
  for (const Slot& slot : slots) {
    if (!slot.is_grad) {
      slot.node->value = slice(slot.offset, slot.node->value.shape());
      continue;
    }
    slot.node->grad = slice(slot.offset, slot.node->value.shape());
  }
  for (const ViewPlacement& view : views) {
    const tensor::BasicTensor<T>& storage = view.root->value;
    view.node->value = storage.Reshape({storage.size()})
                           .Rows(view.offset, view.node->value.size())
                           .Reshape(view.node->value.shape());
  }
  // parameters' gradients: their own buffers, allocated now rather than on the first replay
  for (const auto& p : parameters_) {
    if (!p->grad.defined()) p->grad = tensor::BasicTensor<T>::Zeros(p->value.shape());
  }
  BuildForwardProgram(group_of);
}

template <typename T>
std::vector<int> BasicCompiledGraph<T>::FusionGroups(
    const std::function<Node<T>*(Node<T>*)>& root) const {
  // an elementwise op can run on blocks of rows when each input is either sliced along the same
  // rows (same rank and row count) or constant across rows (fewer dimensions, or one row)
  auto fusible = [](const Node<T>& node) {
    if (node.op == nullptr || !node.op->elementwise || node.is_view || node.value.rank() < 1) {
      return false;
    }
    const int64_t rows = node.value.dim(0);
    if (rows < 2 * kFusionBlockRows) return false;
    for (const auto& input : node.inputs) {
      const tensor::BasicTensor<T>& v = input->value;
      const bool sliced = v.rank() == node.value.rank() && v.dim(0) == rows;
      const bool constant = v.rank() < node.value.rank() || v.dim(0) == 1;
      if (!sliced && !constant) return false;
    }
    return true;
  };
  std::vector<int> group_of(forward_schedule_.size(), -1);
  int groups = 0;
  size_t i = 0;
  while (i < forward_schedule_.size()) {
    if (!fusible(*forward_schedule_[i])) {
      ++i;
      continue;
    }
    // extend while the next op is fusible over the same rows and reads the group's members only
    // directly (a view of a member may shift rows)
    std::unordered_set<Node<T>*> members = {forward_schedule_[i].get()};
    size_t j = i + 1;
    for (; j < forward_schedule_.size(); ++j) {
      const Node<T>& next = *forward_schedule_[j];
      if (!fusible(next) || next.value.dim(0) != forward_schedule_[i]->value.dim(0)) break;
      bool reads_member_view = false;
      for (const auto& input : next.inputs) {
        reads_member_view |= input->is_view && members.count(root(input.get())) > 0;
      }
      if (reads_member_view) break;
      members.insert(forward_schedule_[j].get());
    }
    if (j - i >= 2) {
      for (size_t k = i; k < j; ++k) group_of[k] = groups;
      ++groups;
    }
    i = j;
  }
  return group_of;
}

template <typename T>
void BasicCompiledGraph<T>::BuildForwardProgram(const std::vector<int>& group_of) {
  // block views of the planned buffers, made once: a replay only calls the rules
  forward_program_.clear();
  num_fused_ops_ = 0;
  size_t i = 0;
  while (i < forward_schedule_.size()) {
    const std::shared_ptr<Node<T>>& first = forward_schedule_[i];
    if (group_of[i] < 0) {
      if (!first->is_view) forward_program_.push_back({first.get(), {}});
      ++i;
      continue;
    }
    size_t end = i;
    while (end < forward_schedule_.size() && group_of[end] == group_of[i]) ++end;
    ForwardStep step;
    const int64_t rows = first->value.dim(0);
    for (int64_t r0 = 0; r0 < rows; r0 += kFusionBlockRows) {
      const int64_t count = std::min(kFusionBlockRows, rows - r0);
      for (size_t k = i; k < end; ++k) {
        Node<T>& node = *forward_schedule_[k];
        BlockCall call{&node, {}, node.value.Rows(r0, count)};
        for (const auto& input : node.inputs) {
          const tensor::BasicTensor<T>& v = input->value;
          if (v.rank() == node.value.rank() && v.dim(0) == rows) {
            auto block = std::make_shared<Node<T>>();  // the input's rows [r0, r0 + count)
            block->value = v.Rows(r0, count);
            call.inputs.push_back(std::move(block));
          } else {
            call.inputs.push_back(input);  // constant across rows: whole
          }
        }
        step.blocks.push_back(std::move(call));
      }
    }
    num_fused_ops_ += static_cast<int>(end - i);
    forward_program_.push_back(std::move(step));
    i = end;
  }
}

template <typename T>
absl::Status BasicCompiledGraph<T>::Forward(absl::Span<const tensor::BasicTensor<T>> inputs) {
  if (inputs.size() != inputs_.size()) {
    return absl::InvalidArgumentError(absl::StrCat("compiled graph traced with ", inputs_.size(),
                                                   " inputs, given ", inputs.size()));
  }
  for (size_t i = 0; i < inputs.size(); ++i) {
    if (inputs[i].shape() != inputs_[i]->value.shape()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "compiled graph input ", i, " was traced with shape ", inputs_[i]->value.ShapeString(),
          " but given ", inputs[i].ShapeString(), "; trace a new graph for new shapes"));
    }
  }
  for (size_t i = 0; i < inputs.size(); ++i) inputs_[i]->value.CopyFrom(inputs[i]);
  Forward();
  return absl::OkStatus();
}

template <typename T>
void BasicCompiledGraph<T>::Forward() {
  // views are not replayed: they alias their input's buffer, which was just recomputed
  for (const ForwardStep& step : forward_program_) {
    if (step.node != nullptr) {
      step.node->forward(OpInputs<T>(absl::MakeConstSpan(step.node->inputs)), step.node->value);
      continue;
    }
    for (const BlockCall& call : step.blocks) {
      call.node->forward(OpInputs<T>(absl::MakeConstSpan(call.inputs)), call.output);
    }
  }
}

template <typename T>
void BasicCompiledGraph<T>::Backward() {
  Node<T>& root = *outputs_[0];
  CTXRL_CHECK_EQ(root.value.size(), 1)
      << "CompiledGraph::Backward needs a scalar output 0, got " << root.value.ShapeString();
  CTXRL_CHECK(root.requires_grad) << "CompiledGraph::Backward: output 0 depends on no parameter";
  // every gradient is logically zero again: its first writer this pass overwrites (or zero-
  // fills) whatever an earlier pass or another gradient sharing its slice left there
  for (const auto& p : parameters_) p->grad_stale = true;
  for (const auto& node : backward_schedule_) node->grad_stale = true;
  root.grad.Fill(T(1));
  root.grad_stale = false;
  for (const auto& node : backward_schedule_) {
    const auto inputs = absl::MakeConstSpan(node->inputs);
    GradSink<T> sink(inputs);
    node->backward(OpInputs<T>(inputs), node->value, node->grad, sink);
  }
  // a parameter no rule wrote (its only path carried no gradient rule) reads as zero
  for (const auto& p : parameters_) {
    if (p->grad_stale) p->grad.SetZero();
    p->grad_stale = false;
  }
}

template <typename T>
const tensor::BasicTensor<T>& BasicCompiledGraph<T>::input(int i) const {
  CTXRL_CHECK(i >= 0 && i < num_inputs()) << "input " << i << " of " << num_inputs();
  return inputs_[static_cast<size_t>(i)]->value;
}

template <typename T>
const tensor::BasicTensor<T>& BasicCompiledGraph<T>::output(int i) const {
  CTXRL_CHECK(i >= 0 && i < num_outputs()) << "output " << i << " of " << num_outputs();
  return outputs_[static_cast<size_t>(i)]->value;
}

template <typename T>
std::vector<BasicVar<T>> BasicCompiledGraph<T>::parameters() const {
  std::vector<BasicVar<T>> out;
  for (const auto& p : parameters_) out.emplace_back(p);
  return out;
}

template class BasicCompiledGraph<float>;
template class BasicCompiledGraph<double>;

CompiledGraph& CompiledGraphCache::For(absl::Span<const tensor::Tensor> inputs) {
  auto matches = [&](const CompiledGraph& graph) {
    if (graph.num_inputs() != static_cast<int>(inputs.size())) return false;
    for (int i = 0; i < graph.num_inputs(); ++i) {
      if (graph.input(i).shape() != inputs[static_cast<size_t>(i)].shape()) return false;
    }
    return true;
  };
  if (last_ != nullptr && matches(*last_)) return *last_;
  for (const auto& graph : graphs_) {
    if (matches(*graph)) return *(last_ = graph.get());
  }
  std::vector<tensor::Shape> shapes;
  for (const tensor::Tensor& input : inputs) shapes.push_back(input.shape());
  graphs_.push_back(std::make_unique<CompiledGraph>(CompiledGraph::Trace(fn_, shapes)));
  return *(last_ = graphs_.back().get());
}

}  // namespace ctxrl::autodiff
