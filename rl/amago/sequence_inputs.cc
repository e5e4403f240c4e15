#include "rl/amago/sequence_inputs.h"

#include <algorithm>

#include "base/check.h"

namespace ctxrl::rl::amago {
namespace {

// Checks the window tensors of `batch` for N rows, K tokens, dims o and a; returns K.
int64_t CheckWindows(const TransitionBatch& batch, int64_t o, int64_t a, const char* what) {
  const int64_t n = batch.observations.dim(0);
  CTXRL_CHECK(batch.window_observations.defined() && batch.window_observations.rank() == 3 &&
              batch.window_observations.dim(0) == n && batch.window_observations.dim(1) >= 1)
      << what << ": window observations "
      << (batch.window_observations.defined() ? batch.window_observations.ShapeString()
                                              : "undefined")
      << " for " << n << " rows";
  const int64_t k = batch.window_observations.dim(1);
  CTXRL_CHECK(batch.window_observations.shape() == tensor::Shape({n, k, o}) &&
              batch.window_next_observations.shape() == tensor::Shape({n, k, o}) &&
              batch.window_actions.shape() == tensor::Shape({n, k, a}) &&
              batch.window_rewards.shape() == tensor::Shape({n, k, 1}) &&
              batch.window_firsts.shape() == tensor::Shape({n, k, 1}))
      << what << ": windows obs " << batch.window_observations.ShapeString() << " next "
      << batch.window_next_observations.ShapeString() << " actions "
      << batch.window_actions.ShapeString() << " rewards " << batch.window_rewards.ShapeString()
      << " firsts " << batch.window_firsts.ShapeString() << " for obs " << o << ", actions " << a;
  return k;
}

// Writes one step's input [o, r_prev, a_prev] at `out`; null prev_action: zeros.
void WriteStep(const float* observation, int64_t o, float previous_reward,
               const float* previous_action, const ActionScaling& scaling, float* out) {
  std::copy(observation, observation + o, out);
  const int a = scaling.action_dim();
  if (previous_action == nullptr) {
    std::fill(out + o, out + o + 1 + a, 0.0f);
    return;
  }
  out[o] = previous_reward;
  for (int j = 0; j < a; ++j) out[o + 1 + j] = scaling.Normalize(previous_action[j], j);
}

}  // namespace

ActionScaling ActionScaling::FromBounds(const std::vector<double>& minimum,
                                        const std::vector<double>& maximum) {
  CTXRL_CHECK(!minimum.empty() && minimum.size() == maximum.size())
      << "action bounds of sizes " << minimum.size() << " and " << maximum.size();
  ActionScaling scaling;
  for (size_t j = 0; j < minimum.size(); ++j) {
    CTXRL_CHECK_LT(minimum[j], maximum[j]) << "action bound " << j;
    scaling.scale.push_back(static_cast<float>((maximum[j] - minimum[j]) / 2));
    scaling.bias.push_back(static_cast<float>((maximum[j] + minimum[j]) / 2));
  }
  return scaling;
}

ReplaySequences MakeReplaySequences(const TransitionBatch& batch, const ActionScaling& scaling) {
  const int64_t b = batch.size(), o = batch.observations.dim(1), a = scaling.action_dim();
  const int64_t k = CheckWindows(batch, o, a, "MakeReplaySequences");
  CTXRL_CHECK(batch.actions.shape() == tensor::Shape({b, a}) &&
              batch.next_observations.shape() == tensor::Shape({b, o}) &&
              batch.rewards.size() == b && batch.discounts.size() == b &&
              batch.firsts.defined() && batch.firsts.size() == b)
      << "MakeReplaySequences: actions " << batch.actions.ShapeString() << " next observations "
      << batch.next_observations.ShapeString() << " rewards " << batch.rewards.ShapeString()
      << " discounts " << batch.discounts.ShapeString() << " firsts "
      << (batch.firsts.defined() ? batch.firsts.ShapeString() : "undefined");
  const int64_t l = k + 1, steps = k + 2,
                in = StepInputDim(static_cast<int>(o), static_cast<int>(a));
  ReplaySequences s;
  s.inputs = tensor::Tensor::Empty({b, steps, in});
  s.keep = tensor::Tensor::Empty({b, steps, 1});
  s.actions = tensor::Tensor::Empty({b * l, a});
  s.rewards = tensor::Tensor::Empty({b * l});
  s.discounts = tensor::Tensor::Empty({b * l});
  s.valid = tensor::Tensor::Empty({b * l});
  s.step_valid = tensor::Tensor::Empty({b * steps});
  for (int64_t row = 0; row < b; ++row) {
    // transition j of this row: window token j < K, the sampled transition at j = K
    auto observation = [&](int64_t j) {
      return j < k ? batch.window_observations.data() + (row * k + j) * o
                   : batch.observations.data() + row * o;
    };
    auto action = [&](int64_t j) {
      return j < k ? batch.window_actions.data() + (row * k + j) * a
                   : batch.actions.data() + row * a;
    };
    auto reward = [&](int64_t j) {
      return j < k ? batch.window_rewards[row * k + j] : batch.rewards[row];
    };
    auto first = [&](int64_t j) {
      return (j < k ? batch.window_firsts[row * k + j] : batch.firsts[row]) != 0.0f;
    };
    float* x = s.inputs.data() + row * steps * in;
    for (int64_t p = 0; p <= k; ++p) {
      const bool starts = p == 0 || first(p);
      WriteStep(observation(p), o, starts ? 0.0f : reward(p - 1), starts ? nullptr : action(p - 1),
                scaling, x + p * in);
      s.keep[row * steps + p] = starts ? 0.0f : 1.0f;
    }
    WriteStep(batch.next_observations.data() + row * o, o, reward(k), action(k), scaling,
              x + (k + 1) * in);
    s.keep[row * steps + k + 1] = 1.0f;
    // the sampled transition's episode: no episode start after transition j up to K
    bool same_episode = true;
    for (int64_t j = k; j >= 0; --j) {
      if (j < k && first(j + 1)) same_episode = false;
      const int64_t t = row * l + j;
      s.valid[t] = same_episode ? 1.0f : 0.0f;
      s.step_valid[row * steps + j] = s.valid[t];
      s.rewards[t] = reward(j);
      s.discounts[t] = j < k ? 1.0f : batch.discounts[row];
      for (int64_t i = 0; i < a; ++i) {
        s.actions[t * a + i] = scaling.Normalize(action(j)[i], static_cast<int>(i));
      }
    }
    s.step_valid[row * steps + k + 1] = 1.0f;
  }
  return s;
}

ActingSequences MakeActingSequences(const TransitionBatch& inputs, const ActionScaling& scaling) {
  const int64_t n = inputs.observations.dim(0), o = inputs.observations.dim(1);
  const int64_t a = scaling.action_dim();
  const int64_t k = CheckWindows(inputs, o, a, "MakeActingSequences");
  const int64_t steps = k + 1, in = StepInputDim(static_cast<int>(o), static_cast<int>(a));
  ActingSequences s;
  s.inputs = tensor::Tensor::Empty({n, steps, in});
  s.keep = tensor::Tensor::Empty({n, steps, 1});
  s.starts.assign(static_cast<size_t>(n), 0);
  for (int64_t i = 0; i < n; ++i) {
    const float* obs = inputs.window_observations.data() + i * k * o;
    const float* next = inputs.window_next_observations.data() + i * k * o;
    const float* act = inputs.window_actions.data() + i * k * a;
    const float* rew = inputs.window_rewards.data() + i * k;
    const float* firsts = inputs.window_firsts.data() + i * k;
    float* x = s.inputs.data() + i * steps * in;
    for (int64_t p = 0; p < k; ++p) {
      const bool starts = p == 0 || firsts[p] != 0.0f;
      WriteStep(obs + p * o, o, starts ? 0.0f : rew[p - 1], starts ? nullptr : act + (p - 1) * a,
                scaling, x + p * in);
      s.keep[i * steps + p] = starts ? 0.0f : 1.0f;
    }
    // the current step continues the last token's episode iff it starts at that token's s'
    const float* current = inputs.observations.data() + i * o;
    const float* last_obs = obs + (k - 1) * o;
    const float* last_next = next + (k - 1) * o;
    const float* last_act = act + (k - 1) * a;
    const bool continues = std::equal(current, current + o, last_next);
    const bool padding = std::equal(last_obs, last_obs + o, last_next) && rew[k - 1] == 0.0f &&
                         std::all_of(last_act, last_act + a, [](float v) { return v == 0.0f; });
    const bool starts = !continues || padding;
    s.starts[static_cast<size_t>(i)] = starts ? 1 : 0;
    WriteStep(current, o, starts ? 0.0f : rew[k - 1], starts ? nullptr : last_act, scaling,
              x + k * in);
    s.keep[i * steps + k] = starts ? 0.0f : 1.0f;
  }
  return s;
}

}  // namespace ctxrl::rl::amago
