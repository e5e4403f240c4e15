#include "rl/amago/backbone.h"

#include <vector>

#include "autodiff/ops/activation.h"
#include "autodiff/ops/arithmetic.h"
#include "autodiff/ops/shape.h"
#include "base/check.h"
#include "rl/amago/amago_config.h"

namespace ctxrl::rl::amago {

Backbone::Backbone(const AmagoConfig& config, int64_t input_dim, Rng& rng)
    : input_dim_(input_dim), state_dim_(config.state_dim()) {
  CTXRL_CHECK_GE(input_dim, 1) << "Backbone input_dim";
  std::vector<int64_t> sizes = {input_dim};
  for (int64_t width : TstepHiddenSizes(config)) sizes.push_back(width);
  sizes.push_back(config.tstep_output_dim());
  tstep_ = std::make_unique<nn::Mlp>(sizes, rng, nn::Activation::kLeakyRelu);
  tstep_norm_ = std::make_unique<nn::LayerNorm>(config.tstep_output_dim());
  parameters_.Extend("tstep.mlp", tstep_->parameters());
  parameters_.Extend("tstep.norm", tstep_norm_->parameters());
  int64_t last = 0;
  if (config.traj_encoder() == TRAJ_ENCODER_GRU) {
    gru_ = std::make_unique<nn::Gru>(config.tstep_output_dim(), config.gru_hidden(),
                                     config.gru_layers(), rng);
    parameters_.Extend("gru", gru_->parameters());
    last = config.gru_hidden();
  } else {
    ff_in_ = std::make_unique<nn::Linear>(config.tstep_output_dim(), state_dim_, true, rng);
    ff_1_ = std::make_unique<nn::Linear>(state_dim_, config.ff_hidden(), true, rng);
    ff_2_ = std::make_unique<nn::Linear>(config.ff_hidden(), state_dim_, true, rng);
    parameters_.Extend("ff.in", ff_in_->parameters());
    parameters_.Extend("ff.block.1", ff_1_->parameters());
    parameters_.Extend("ff.block.2", ff_2_->parameters());
    last = state_dim_;
  }
  out_ = std::make_unique<nn::Linear>(last, state_dim_, true, rng);
  out_norm_ = std::make_unique<nn::LayerNorm>(state_dim_);
  parameters_.Extend("out", out_->parameters());
  parameters_.Extend("out_norm", out_norm_->parameters());
}

autodiff::Var Backbone::Timestep(const autodiff::Var& x) const {
  return tstep_norm_->Forward(tstep_->Forward(x));
}

autodiff::Var Backbone::FeedForward(const autodiff::Var& e) const {
  const autodiff::Var y = autodiff::LeakyRelu(ff_in_->Forward(e));
  // FFBlock: x + lrelu(ff2(lrelu(ff1(x))))
  const autodiff::Var block =
      autodiff::LeakyRelu(ff_2_->Forward(autodiff::LeakyRelu(ff_1_->Forward(y))));
  return y + block;
}

autodiff::Var Backbone::Forward(const autodiff::Var& x, const autodiff::Var& keep) const {
  CTXRL_CHECK(x.rank() == 3 && x.dim(2) == input_dim_)
      << "Backbone input " << x.ShapeString() << " for input_dim " << input_dim_;
  const autodiff::Var e = Timestep(x);
  const autodiff::Var h = gru_ != nullptr ? nn::GruForward(gru_->weights(), e, {}, keep).sequence
                                          : FeedForward(e);
  return out_norm_->Forward(out_->Forward(h));
}

autodiff::Var Backbone::ForwardLast(const autodiff::Var& x, const autodiff::Var& keep) const {
  CTXRL_CHECK(x.rank() == 3 && x.dim(2) == input_dim_)
      << "Backbone input " << x.ShapeString() << " for input_dim " << input_dim_;
  const int64_t b = x.dim(0), t = x.dim(1);
  autodiff::Var h;
  if (gru_ != nullptr) {
    const autodiff::Var sequence = nn::GruForward(gru_->weights(), Timestep(x), {}, keep).sequence;
    h = autodiff::Reshape(autodiff::Slice(sequence, 1, t - 1, 1), {b, sequence.dim(2)});
  } else {
    // memoryless: only the last step's input matters
    h = FeedForward(Timestep(autodiff::Reshape(autodiff::Slice(x, 1, t - 1, 1), {b, input_dim_})));
  }
  return out_norm_->Forward(out_->Forward(h));
}

}  // namespace ctxrl::rl::amago
