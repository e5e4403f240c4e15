// File: nn/adapted_mlp.h
//
// The one network shape of SAC's actor and critics and of the forward dynamics model
// (docs/architecture.md, "networks"): an MLP trunk, an optional adapter slot after it, and
// named linear heads.
//   h = ReLU(W_L·…ReLU(W_1·x + b_1)… + b_L)    trunk, hidden sizes e.g. [256, 256]
//   with an adapter slot the trunk's last ReLU is dropped (the reference's
//   hypernet_pre_activation = False) and   h ← ReLU(h + A(h)),
//   A's weights given per sample (nn/adapter.h: formed or factored);
//   y_i = head_i(h)                            one Linear per head.
// Without the slot this is CleanRL's Sequential(Linear, ReLU, Linear, ReLU, head): the trunk is
// an Mlp with a ReLU after every layer, built and run exactly as before the slot existed.
//
//   AdaptedMlp q(/*input=*/obs + act, {256, 256}, {{"q", 1}}, /*adapter_slot=*/false, rng);
//   Var value = q.Forward(x)[0];                          // [B, 1]
//   AdaptedMlp pi(obs, {256, 256}, {{"mean", a}, {"log_std", a}}, /*adapter_slot=*/true, rng);
//   std::vector<Var> out = pi.Forward(s, hnet.Factored(z)); // out[0] mean, out[1] log_std
#ifndef CTXRL_NN_ADAPTED_MLP_H_
#define CTXRL_NN_ADAPTED_MLP_H_

#include <cstdint>
#include <string>
#include <vector>

#include "autodiff/var.h"
#include "base/rng.h"
#include "nn/adapter.h"
#include "nn/linear.h"
#include "nn/mlp.h"
#include "nn/parameter_set.h"

namespace ctxrl::nn {

// One output head: a Linear from the trunk's width to `size`, called `name`.
struct HeadSpec {
  std::string name;
  int64_t size = 0;
};

class AdaptedMlp {
 public:
  // Layers drawn from `rng` in order: trunk (input → hidden[0] → …), then the heads in the
  // given order. Parameters "trunk.<l>.weight", "trunk.<l>.bias", "<head>.weight",
  // "<head>.bias". REQUIRES: input > 0; hidden non-empty and positive; heads non-empty with
  // positive sizes and distinct names.
  AdaptedMlp(int64_t input, const std::vector<int64_t>& hidden, const std::vector<HeadSpec>& heads,
             bool adapter_slot, Rng& rng);

  // x: [B, input] -> one [B, heads[i].size] per head, in order. `adapter`: the slot's weights
  // (for h of width hidden.back()); REQUIRES: given exactly when the network has the slot
  // (CHECK-fails saying which). `frozen`: the network's own parameters enter as constants, so
  // a loss through it reaches x and the adapter weights but none of its parameters (SAC's
  // critics inside the actor loss).
  std::vector<autodiff::Var> Forward(const autodiff::Var& x, const AdapterWeights& adapter = {},
                                     bool frozen = false) const;

  // Several networks whose adapters apply the same weights to the same rows (one set per row,
  // as DMA*-SH's shared weights): their trunks, then one adapter application for all of them —
  // the per-row weights are read once, not once per network — then their heads. The same
  // numbers as Forward on each, up to float rounding (the adapter's products are grouped
  // differently). xs[i]: [B, input of networks[i]]; frozen[i] as Forward's `frozen`.
  // REQUIRES: every network has a slot and the same width; weights for B rows.
  static std::vector<std::vector<autodiff::Var>> ForwardSharingAdapter(
      const std::vector<const AdaptedMlp*>& networks, const std::vector<autodiff::Var>& xs,
      const GeneratedWeights<float>& weights, const std::vector<bool>& frozen);

  int64_t input_size() const { return trunk_.in_features(); }
  // The trunk's output width (the adapter's feature count).
  int64_t width() const { return trunk_.out_features(); }
  bool has_adapter_slot() const { return adapter_slot_; }
  const Mlp& trunk() const { return trunk_; }
  const std::vector<Linear>& heads() const { return heads_; }
  const ParameterSet& parameters() const { return parameters_; }

 private:
  autodiff::Var Trunk(const autodiff::Var& x, bool frozen) const;
  std::vector<autodiff::Var> Heads(const autodiff::Var& h, bool frozen) const;

  bool adapter_slot_;
  Mlp trunk_;
  std::vector<Linear> heads_;
  ParameterSet parameters_;
};

}  // namespace ctxrl::nn

#endif  // CTXRL_NN_ADAPTED_MLP_H_
