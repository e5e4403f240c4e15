#include "contextual/context_encoder.h"

#include <cstring>

#include "autodiff/ops/ops.h"
#include "base/check.h"
#include "nn/window.h"

namespace ctxrl::contextual {
namespace {

using autodiff::Var;
using tensor::Tensor;

int64_t SubsetOf(const EncoderConfig& config, int64_t window) {
  // Python's int(): the paper's 128 · 0.2 ≈ 25
  return static_cast<int64_t>(config.subset_fraction() * static_cast<double>(window));
}

}  // namespace

Var GaussianKlToStandardNormal(const Var& mean, const Var& variance) {
  return autodiff::MulScalar(
      autodiff::Mean(autodiff::AddScalar(
          variance + autodiff::Square(mean) - autodiff::Log(variance), -1.0)),
      0.5);
}

ContextEncoder::ContextEncoder(const EncoderConfig& config, int64_t observation_dim,
                               int64_t action_dim, int64_t window, Rng& init)
    : config_(config),
      observation_dim_(observation_dim),
      action_dim_(action_dim),
      window_(window),
      subset_(SubsetOf(config, window)),
      embedding_(2 * observation_dim + action_dim, config.embedding_dim(), /*bias=*/false, init),
      lstm_(config.embedding_dim(), config.lstm_hidden(), /*layers=*/1, init),
      output_((config.lstm_summary() == LSTM_SUMMARY_HIDDEN ? 1 : 2) * config.lstm_hidden(),
              config.z_dim(), /*bias=*/false, init) {
  CTXRL_CHECK(window_ >= 1 && subset_ >= 1 && subset_ <= window_)
      << "context encoder window " << window_ << " subset " << subset_;
  parameters_.Extend("embedding", embedding_.parameters());
  if (config.input_norm() == NORM_LAYER_NORM) {
    input_layer_norm_ = std::make_unique<nn::LayerNorm>(config.embedding_dim());
    parameters_.Extend("input_norm", input_layer_norm_->parameters());
  } else if (config.input_norm() == NORM_WINDOW_NORM) {
    window_norm_ = std::make_unique<nn::WindowNorm>(config.embedding_dim());
    parameters_.Extend("input_norm", window_norm_->parameters());
  }
  parameters_.Extend("lstm", lstm_.parameters());
  parameters_.Extend(config.probabilistic() ? "mean" : "output", output_.parameters());
  const bool output_layer_norm =
      config.probabilistic() ? config.layer_norm_gaussian_heads()
                             : config.output_norm() == NORM_LAYER_NORM;
  if (output_layer_norm) {
    output_layer_norm_ = std::make_unique<nn::LayerNorm>(config.z_dim());
    parameters_.Extend(config.probabilistic() ? "mean_norm" : "output_norm",
                       output_layer_norm_->parameters());
  }
  if (config.probabilistic()) {
    variance_ = std::make_unique<nn::Linear>(output_.in_features(), config.z_dim(), false, init);
    parameters_.Extend("variance", variance_->parameters());
    if (config.layer_norm_gaussian_heads()) {
      variance_layer_norm_ = std::make_unique<nn::LayerNorm>(config.z_dim());
      parameters_.Extend("variance_norm", variance_layer_norm_->parameters());
    }
  }
}

Tensor ContextEncoder::Tokens(const rl::TransitionBatch& batch) {
  const Tensor& s = batch.window_observations;
  const Tensor& a = batch.window_actions;
  const Tensor& s2 = batch.window_next_observations;
  CTXRL_CHECK(s.defined() && a.defined() && s2.defined() && s.rank() == 3 &&
              s2.shape() == s.shape() && a.rank() == 3 && a.dim(0) == s.dim(0) &&
              a.dim(1) == s.dim(1))
      << "context windows: observations " << (s.defined() ? s.ShapeString() : "undefined")
      << " actions " << (a.defined() ? a.ShapeString() : "undefined");
  const int64_t rows = s.dim(0) * s.dim(1), o = s.dim(2), n = a.dim(2), width = 2 * o + n;
  Tensor tokens = Tensor::Empty({s.dim(0), s.dim(1), width});
  for (int64_t r = 0; r < rows; ++r) {
    float* t = tokens.data() + r * width;
    const float* obs = s.data() + r * o;
    const float* next = s2.data() + r * o;
    std::memcpy(t, obs, sizeof(float) * static_cast<size_t>(o));
    std::memcpy(t + o, a.data() + r * n, sizeof(float) * static_cast<size_t>(n));
    for (int64_t j = 0; j < o; ++j) t[o + n + j] = next[j] - obs[j];
  }
  return tokens;
}

std::vector<Tensor> ContextEncoder::Inputs(const rl::TransitionBatch& batch, bool training,
                                           Rng& rng) const {
  const Tensor tokens = Tokens(batch);
  const int64_t b = tokens.dim(0), k = subset_, width = tokens.dim(2);
  CTXRL_CHECK(tokens.dim(1) == window_ && width == 2 * observation_dim_ + action_dim_)
      << "context windows " << tokens.ShapeString() << " for an encoder of window " << window_
      << " and token width " << 2 * observation_dim_ + action_dim_;
  const int64_t segments[3] = {observation_dim_, action_dim_, observation_dim_};
  const bool mask = training && config_.mask_rate() > 0;
  // which tokens each row keeps: a random subset in random order, or evenly spaced ones
  std::vector<int64_t> chosen(static_cast<size_t>(b * k));
  const std::vector<int64_t> spaced = nn::EvenlySpacedIndices(window_, k);
  for (int64_t i = 0; i < b; ++i) {
    if (training) {
      const std::vector<int> permutation = rng.Permutation(static_cast<int>(window_));
      for (int64_t j = 0; j < k; ++j) chosen[i * k + j] = permutation[static_cast<size_t>(j)];
    } else {
      for (int64_t j = 0; j < k; ++j) chosen[i * k + j] = spaced[static_cast<size_t>(j)];
    }
  }
  // zeroes each of s, a, Δs of one token with probability p
  const auto mask_token = [&](float* token) {
    int64_t offset = 0;
    for (int64_t width_of_segment : segments) {
      if (rng.Bernoulli(config_.mask_rate())) {
        std::memset(token + offset, 0, sizeof(float) * static_cast<size_t>(width_of_segment));
      }
      offset += width_of_segment;
    }
  };
  std::vector<Tensor> inputs;
  if (config_.input_norm() != NORM_WINDOW_NORM) {
    Tensor selected = Tensor::Empty({b, k, width});
    for (int64_t i = 0; i < b; ++i) {
      for (int64_t j = 0; j < k; ++j) {
        float* token = selected.data() + (i * k + j) * width;
        std::memcpy(token, tokens.data() + (i * window_ + chosen[i * k + j]) * width,
                    sizeof(float) * static_cast<size_t>(width));
        if (mask) mask_token(token);
      }
    }
    inputs.push_back(selected);
  } else {
    Tensor window = tokens.Clone();
    if (mask) {
      for (int64_t r = 0; r < b * window_; ++r) mask_token(window.data() + r * width);
    }
    Tensor choice = Tensor::Zeros({b, k, window_});
    for (int64_t i = 0; i < b; ++i) {
      for (int64_t j = 0; j < k; ++j) choice[(i * k + j) * window_ + chosen[i * k + j]] = 1.0f;
    }
    inputs.push_back(window);
    inputs.push_back(choice);
  }
  if (config_.probabilistic()) {
    Tensor noise = Tensor::Zeros({b, config_.z_dim()});
    if (training) rng.FillNormal(absl::MakeSpan(noise.data(), noise.size()), 0.0f, 1.0f);
    inputs.push_back(noise);
  }
  return inputs;
}

Var ContextEncoder::Normalize(const Var& x, Norm norm, const nn::LayerNorm* layer_norm) const {
  switch (norm) {
    case NORM_LAYER_NORM:
      return layer_norm->Forward(x);
    case NORM_AVG_L1:
      return nn::AvgL1Norm(x);
    case NORM_SIM_NORM:
      return nn::SimNorm(x, config_.simnorm_group());
    case NORM_WINDOW_NORM:
      return window_norm_->Forward(x);
    default:
      return x;
  }
}

ContextEncoder::Encoding ContextEncoder::Forward(absl::Span<const Var> inputs,
                                                 bool training) const {
  Var x;
  if (config_.input_norm() != NORM_WINDOW_NORM) {
    x = Normalize(embedding_.Forward(inputs[0]), config_.input_norm(), input_layer_norm_.get());
  } else {
    // statistics over the whole window, then the chosen tokens by a one-hot product
    x = autodiff::BatchedMatMul(inputs[1], window_norm_->Forward(embedding_.Forward(inputs[0])));
  }
  const nn::LstmOutput<float> lstm = lstm_.Forward(x);
  const Var summary = config_.lstm_summary() == LSTM_SUMMARY_HIDDEN
                          ? lstm.h[0]
                          : autodiff::Concat(std::vector<Var>{lstm.h[0], lstm.c[0]}, 1);
  Encoding encoding;
  if (!config_.probabilistic()) {
    encoding.z = Normalize(output_.Forward(summary), config_.output_norm(),
                           output_layer_norm_.get());
    return encoding;
  }
  Var mean = output_.Forward(summary), variance = variance_->Forward(summary);
  if (output_layer_norm_ != nullptr) mean = output_layer_norm_->Forward(mean);
  if (variance_layer_norm_ != nullptr) variance = variance_layer_norm_->Forward(variance);
  encoding.mean = mean;
  encoding.variance = autodiff::Softplus(variance);
  // reparameterised z = μ + σ·ε in training; μ at evaluation
  const Var& noise = inputs[inputs.size() - 1];
  encoding.z = training ? mean + autodiff::Sqrt(encoding.variance) * noise : mean;
  return encoding;
}

}  // namespace ctxrl::contextual
