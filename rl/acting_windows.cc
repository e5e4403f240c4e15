#include "rl/acting_windows.h"

#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {

ActingWindows::ActingWindows(int num_envs, int window, int observation_dim, int action_dim)
    : k_(window), o_(observation_dim), a_(action_dim), tokens_(num_envs) {
  CTXRL_CHECK(num_envs >= 1 && window >= 0 && observation_dim >= 1 && action_dim >= 1)
      << "ActingWindows envs " << num_envs << " window " << window << " obs " << observation_dim
      << " act " << action_dim;
}

void ActingWindows::Pad(int i, absl::Span<const double> first) {
  tokens_[i].clear();
  for (int k = 0; k < k_; ++k) {
    tokens_[i].push_back({{first.begin(), first.end()},
                          std::vector<double>(a_, 0.0),
                          {first.begin(), first.end()},
                          0.0,
                          /*first=*/k == 0});
  }
}

void ActingWindows::Push(int i, const TransitionView& t) {
  if (k_ == 0) return;
  tokens_[i].push_back({{t.observation.begin(), t.observation.end()},
                        {t.action.begin(), t.action.end()},
                        {t.next_observation.begin(), t.next_observation.end()},
                        t.reward,
                        t.first});
  while (static_cast<int>(tokens_[i].size()) > k_) tokens_[i].pop_front();
}

std::vector<TransitionView> ActingWindows::Views(int i) const {
  std::vector<TransitionView> views;
  for (const Token& t : tokens_[i]) {
    views.push_back({t.observation, t.action, t.reward, t.next_observation, 1.0, t.first});
  }
  return views;
}

void ActingWindows::Fill(TransitionBatch& batch) const {
  if (k_ == 0) return;
  const int64_t n = static_cast<int64_t>(tokens_.size());
  batch.window_observations = tensor::Tensor::Empty({n, k_, o_});
  batch.window_actions = tensor::Tensor::Empty({n, k_, a_});
  batch.window_rewards = tensor::Tensor::Empty({n, k_, 1});
  batch.window_next_observations = tensor::Tensor::Empty({n, k_, o_});
  batch.window_firsts = tensor::Tensor::Empty({n, k_, 1});
  for (int64_t i = 0; i < n; ++i) {
    CTXRL_CHECK_EQ(static_cast<int>(tokens_[i].size()), k_) << "window of instance " << i;
    for (int k = 0; k < k_; ++k) {
      const Token& t = tokens_[i][k];
      const int64_t w = i * k_ + k;
      for (int j = 0; j < o_; ++j) {
        batch.window_observations[w * o_ + j] = static_cast<float>(t.observation[j]);
        batch.window_next_observations[w * o_ + j] = static_cast<float>(t.next_observation[j]);
      }
      for (int j = 0; j < a_; ++j) {
        batch.window_actions[w * a_ + j] = static_cast<float>(t.action[j]);
      }
      batch.window_rewards[w] = static_cast<float>(t.reward);
      batch.window_firsts[w] = t.first ? 1.0f : 0.0f;
    }
  }
}

void ActingWindows::SaveState(ActingWindowsState* state) const {
  state->Clear();
  for (const std::deque<Token>& tokens : tokens_) {
    ActingWindowsState::Instance* instance = state->add_instances();
    for (const Token& t : tokens) {
      WindowToken* token = instance->add_tokens();
      token->mutable_observation()->Add(t.observation.begin(), t.observation.end());
      token->mutable_action()->Add(t.action.begin(), t.action.end());
      token->mutable_next_observation()->Add(t.next_observation.begin(), t.next_observation.end());
      token->set_reward(t.reward);
      token->set_first(t.first);
    }
  }
}

absl::Status ActingWindows::RestoreState(const ActingWindowsState& state) {
  if (state.instances_size() != static_cast<int>(tokens_.size())) {
    return absl::InvalidArgumentError(absl::StrCat("acting window state has ",
                                                   state.instances_size(), " instances; expected ",
                                                   tokens_.size()));
  }
  for (int i = 0; i < state.instances_size(); ++i) {
    const auto& tokens = state.instances(i).tokens();
    bool fits = tokens.size() <= k_;
    for (const WindowToken& t : tokens) {
      fits = fits && t.observation_size() == o_ && t.next_observation_size() == o_ &&
             t.action_size() == a_;
    }
    if (!fits) {
      return absl::InvalidArgumentError(absl::StrCat(
          "acting window state of instance ", i, " does not fit windows of ", k_,
          " tokens of observation size ", o_, " and action size ", a_));
    }
  }
  for (int i = 0; i < state.instances_size(); ++i) {
    std::deque<Token>& tokens = tokens_[static_cast<size_t>(i)];
    tokens.clear();
    for (const WindowToken& t : state.instances(i).tokens()) {
      tokens.push_back({{t.observation().begin(), t.observation().end()},
                        {t.action().begin(), t.action().end()},
                        {t.next_observation().begin(), t.next_observation().end()},
                        t.reward(),
                        t.first()});
    }
  }
  return absl::OkStatus();
}

}  // namespace ctxrl::rl
