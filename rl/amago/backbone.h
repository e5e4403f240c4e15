// File: rl/amago/backbone.h
//
// AMAGO's shared sequence backbone: a timestep encoder on every step's input, then a
// trajectory encoder over the sequence, whose output s_rep is what actor and critics read
// (amago/nets/tstep_encoders.py, traj_encoders.py):
//   timestep  e_t = LayerNorm(MLP(x_t)),  x_t = InputNorm([o_t, r_{t-1}, a_{t-1}]) (normalised
//             by the caller, rl/amago/input_norm.h); MLP in -> 512 -> 512 -> 256, leaky ReLU;
//   GRU       s_t = LayerNorm(Linear(GRU(e)_t)), a 2-layer GRU (256) from a zero state, zeroed
//             again before every step that starts an episode (keep = 0);
//   FF        s_t = LayerNorm(Linear(y + lrelu(W2 lrelu(W1 y)))), y = lrelu(Linear(e_t)):
//             per step, no memory.
// Widths from AmagoConfig. One backbone, trained end to end by the agent's combined loss (no
// target copy: the targets read the online s_rep, detached).
#ifndef CTXRL_RL_AMAGO_BACKBONE_H_
#define CTXRL_RL_AMAGO_BACKBONE_H_

#include <cstdint>
#include <memory>

#include "autodiff/var.h"
#include "base/rng.h"
#include "nn/gru.h"
#include "nn/linear.h"
#include "nn/mlp.h"
#include "nn/normalization.h"
#include "nn/parameter_set.h"
#include "rl/amago/amago_config.pb.h"

namespace ctxrl::rl::amago {

class Backbone {
 public:
  // Parameters drawn from `rng` (timestep MLP, then GRU or FF layers, then the output Linear).
  // REQUIRES: a config that passed ValidateAmagoConfig; input_dim >= 1.
  Backbone(const AmagoConfig& config, int64_t input_dim, Rng& rng);

  // s_rep of every step: x [B, T, input_dim], keep [B, T, 1] (0 before a step that starts an
  // episode) -> [B, T, state_dim].
  autodiff::Var Forward(const autodiff::Var& x, const autodiff::Var& keep) const;
  // s_rep of the last step only, [B, state_dim] (equal to Forward's last step; the FF encoder
  // then reads the last input alone).
  autodiff::Var ForwardLast(const autodiff::Var& x, const autodiff::Var& keep) const;

  int64_t input_dim() const { return input_dim_; }
  int64_t state_dim() const { return state_dim_; }
  bool recurrent() const { return gru_ != nullptr; }
  // "tstep.mlp.…", "tstep.norm.…", then "gru.…" or "ff.…", and "out.…", "out_norm.…".
  const nn::ParameterSet& parameters() const { return parameters_; }

 private:
  // e_t for x [..., input_dim] -> [..., tstep_output_dim]
  autodiff::Var Timestep(const autodiff::Var& x) const;
  // the FF encoder on e [..., tstep_output_dim] -> pre-norm [..., state_dim]
  autodiff::Var FeedForward(const autodiff::Var& e) const;

  int64_t input_dim_;
  int64_t state_dim_;
  std::unique_ptr<nn::Mlp> tstep_;
  std::unique_ptr<nn::LayerNorm> tstep_norm_;
  std::unique_ptr<nn::Gru> gru_;                       // GRU encoder
  std::unique_ptr<nn::Linear> ff_in_, ff_1_, ff_2_;    // FF encoder
  std::unique_ptr<nn::Linear> out_;
  std::unique_ptr<nn::LayerNorm> out_norm_;
  nn::ParameterSet parameters_;
};

}  // namespace ctxrl::rl::amago

#endif  // CTXRL_RL_AMAGO_BACKBONE_H_
