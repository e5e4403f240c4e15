// File: rl/amago/actor.h
//
// AMAGO's actor (amago/nets/actor_critic.py Actor, policy_dists.py): an MLP on s_rep
// (256 -> 256, leaky ReLU) whose output holds one tanh-Gaussian per discount g:
//   raw [R, G * 2A] -> per g: mean [A], then raw log std [A];
//   log_std = low + (high - low) (tanh(raw) + 1) / 2        (in [-5, 2])
//   a = tanh(u), u ~ N(mean, exp(log_std)^2)                 (actions in [-1, 1])
// The log-density of a given action is that of torch's TransformedDistribution with AMAGO's
// TanhTransform: u = atanh(clip(a, -0.99, 0.99)),
//   log pi(a) = sum_A [log N(u; mean, std) - 2 (log 2 - u - softplus(-2u))],
// clamped to [-1e3, 1e3]. The head of the acting discount is the last (g = G - 1).
#ifndef CTXRL_RL_AMAGO_ACTOR_H_
#define CTXRL_RL_AMAGO_ACTOR_H_

#include <cstdint>
#include <memory>

#include "autodiff/var.h"
#include "base/rng.h"
#include "nn/mlp.h"
#include "nn/parameter_set.h"
#include "rl/amago/amago_config.pb.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {

template <typename T>
struct GaussianHeads {
  autodiff::BasicVar<T> mean;     // [R, G, A]
  autodiff::BasicVar<T> log_std;  // [R, G, A], squashed into [low, high]
};

// The actor MLP's output raw [R, G * 2A] as G heads. CHECK-fails naming the shape when
// raw.dim(1) != G * 2A.
template <typename T>
GaussianHeads<T> SplitGaussianHeads(const autodiff::BasicVar<T>& raw, int64_t num_gammas,
                                    int64_t action_dim, double log_std_low, double log_std_high);

// What log pi(a|s) needs of fixed (buffer) actions a [R, A] in [-1, 1], constants of a batch:
// pre_tanh u = atanh(clip(a, -0.99, 0.99)) [R, 1, A] and the summed log-Jacobian
// sum_A 2 (log 2 - u - softplus(-2u)) [R, 1, 1].
struct BufferActionTerms {
  tensor::Tensor pre_tanh;
  tensor::Tensor log_jacobian;
};
BufferActionTerms MakeBufferActionTerms(const tensor::Tensor& actions);

// log pi(a|s) of the buffer actions under every head: heads [R, G, A], pre_tanh [R, 1, A],
// log_jacobian [R, 1, 1] -> [R, G, 1] (see the file comment). Gradients reach mean and log_std.
template <typename T>
autodiff::BasicVar<T> TanhGaussianLogProb(const GaussianHeads<T>& heads,
                                          const autodiff::BasicVar<T>& pre_tanh,
                                          const autodiff::BasicVar<T>& log_jacobian);

// K reparameterised samples per head: tanh(mean + exp(log_std) * noise), noise [R, K, G, A]
// standard normal -> [R, K * G, A], ordered (sample, head) within each row.
template <typename T>
autodiff::BasicVar<T> SampleTanhGaussian(const GaussianHeads<T>& heads,
                                         const autodiff::BasicVar<T>& noise);

class Actor {
 public:
  // REQUIRES: a config that passed ValidateAmagoConfig; dims >= 1.
  Actor(const AmagoConfig& config, int64_t state_dim, int64_t action_dim, int num_gammas,
        Rng& rng);

  // states [R, state_dim] -> G heads [R, G, A].
  GaussianHeads<float> Forward(const autodiff::Var& states) const;

  int num_gammas() const { return num_gammas_; }
  int64_t action_dim() const { return action_dim_; }
  const nn::ParameterSet& parameters() const { return mlp_->parameters(); }

 private:
  int num_gammas_;
  int64_t action_dim_;
  double log_std_low_, log_std_high_;
  std::unique_ptr<nn::Mlp> mlp_;
};

}  // namespace ctxrl::rl::amago

#endif  // CTXRL_RL_AMAGO_ACTOR_H_
