// File: nn/term_steps.h
//
// A loss that is the sum of n terms over the same named inputs, each term training parameters
// of its own with its own optimizer (SAC's two critics; the two target critics of a TD target,
// evaluated without a gradient), run as its declared structure allows:
//
//   independent  n NamedSteps (nn/named_step.h), side by side on the GEMM threads
//                (tensor/gemm.h): every term's forward pass at once, then every term's backward
//                pass and optimizer step at once (in turn on one thread). Adam is elementwise,
//                so this is one optimizer's step over the sum.
//   shared       the terms read weights formed once for all of them (the adapter weights a
//                hypernetwork forms from a context, DMA*-SH's): one NamedStep on `joint`,
//                which computes every term in one graph (reading the formed weights once), with
//                the sum of the term losses as its loss.
//
// Both modes give the same numbers (values, gradients, steps), by term and by name:
//
//   TermSteps<CriticTermInputs, CriticTermOutputs> critics(
//       {/*terms=*/2, /*shared=*/CriticsShareAdapter(model, /*target=*/false)},
//       [&](int i, const CriticTermInputs<Var>& in) { return CriticTerm(model, i, in); },
//       [&](const CriticTermInputs<Var>& in) { return CriticTerms(model, in); },
//       /*compiled=*/true);
//   const std::vector<CriticTermOutputs<Tensor>>& terms = critics.Run({s, a, y});
//   critics.Apply({&q1_adam, &q2_adam});
//
// REQUIRES: Outputs has no list field, and its first field is the term's loss (one element).
#ifndef CTXRL_NN_TERM_STEPS_H_
#define CTXRL_NN_TERM_STEPS_H_

#include <cstddef>
#include <functional>
#include <memory>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/types/span.h"
#include "autodiff/var.h"
#include "base/check.h"
#include "nn/adam.h"
#include "nn/named_step.h"
#include "tensor/gemm.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {

// How a TermSteps' terms may run.
struct TermStructure {
  int terms = 1;
  // the terms read weights formed once for all of them: one graph, not side by side
  bool shared = false;
};

template <template <typename> class Inputs, template <typename> class Outputs>
class TermSteps {
 public:
  // Term i's outputs (its loss first); what an independent term computes.
  using Term = std::function<Outputs<autodiff::Var>(int term, const Inputs<autodiff::Var>&)>;
  // Every term's outputs, in term order, in one graph; what shared terms compute.
  using Joint =
      std::function<std::vector<Outputs<autodiff::Var>>(const Inputs<autodiff::Var>&)>;

  TermSteps(TermStructure structure, Term term, Joint joint, bool compiled)
      : structure_(structure), term_outputs_(structure.terms) {
    CTXRL_CHECK(structure.terms >= 1) << "TermSteps with " << structure.terms << " terms";
    if (structure.shared) {
      joint_ = std::make_unique<JointStep>(
          [joint = std::move(joint), n = structure.terms](const Inputs<autodiff::Var>& in) {
            std::vector<Outputs<autodiff::Var>> terms = joint(in);
            CTXRL_CHECK(static_cast<int>(terms.size()) == n)
                << "TermSteps' joint function gave " << terms.size() << " terms; declared " << n;
            SummedTerms<autodiff::Var> out;
            std::vector<autodiff::Var> fields;
            for (Outputs<autodiff::Var>& t : terms) {
              const autodiff::Var loss = std::get<0>(t.Fields());
              out.loss = out.loss.defined() ? out.loss + loss : loss;
              FlattenFields(t, fields);
              out.term_fields.insert(out.term_fields.end(), fields.begin(), fields.end());
            }
            return out;
          },
          compiled);
      return;
    }
    for (int i = 0; i < structure.terms; ++i) {
      steps_.push_back(std::make_unique<NamedStep<Inputs, Outputs>>(
          [term, i](const Inputs<autodiff::Var>& in) { return term(i, in); }, compiled));
    }
  }

  // Runs every term on `inputs`; their outputs by term and name, valid until the next Run.
  const std::vector<Outputs<tensor::Tensor>>& Run(const Inputs<tensor::Tensor>& inputs) {
    if (joint_ != nullptr) {
      const SummedTerms<tensor::Tensor>& out = joint_->Run(inputs);
      const size_t fields = out.term_fields.size() / term_outputs_.size();
      for (size_t i = 0; i < term_outputs_.size(); ++i) {
        term_outputs_[i] = UnflattenFields<Outputs<tensor::Tensor>>(out.term_fields, i * fields);
      }
      return term_outputs_;
    }
    EachTerm([&](int i) { term_outputs_[i] = steps_[i]->Run(inputs); });
    return term_outputs_;
  }

  // After Run: back-propagates every term's loss and steps optimizers[i] (which holds term i's
  // parameters). REQUIRES: one optimizer per term.
  void Apply(absl::Span<Adam* const> optimizers) {
    CTXRL_CHECK(static_cast<int>(optimizers.size()) == structure_.terms)
        << "TermSteps::Apply with " << optimizers.size() << " optimizers for "
        << structure_.terms << " terms";
    if (joint_ != nullptr) {
      joint_->Apply(optimizers);
      return;
    }
    EachTerm([&](int i) { steps_[i]->Apply(*optimizers[i]); });
  }

  const TermStructure& structure() const { return structure_; }

 private:
  template <typename T>
  struct SummedTerms {
    T loss;                      // the terms' losses added in term order
    std::vector<T> term_fields;  // each term's fields in turn
    auto Fields() { return std::tie(loss, term_fields); }
  };
  using JointStep = NamedStep<Inputs, SummedTerms>;

  // f(i) for every term, the terms shared out over the GEMM threads.
  template <typename F>
  void EachTerm(const F& f) {
    const int n = structure_.terms;
    tensor::ParallelOnGemmThreads([&](int part, int parts) {
      for (int i = part; i < n; i += parts) f(i);
    });
  }

  TermStructure structure_;
  std::vector<std::unique_ptr<NamedStep<Inputs, Outputs>>> steps_;  // independent
  std::unique_ptr<JointStep> joint_;                                // shared
  std::vector<Outputs<tensor::Tensor>> term_outputs_;
};

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_TERM_STEPS_H_
