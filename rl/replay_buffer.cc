#include "rl/replay_buffer.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "base/check.h"

namespace ctxrl::rl {
namespace {

void CopyToFloat(absl::Span<const double> from, float* to, int expected, const char* what) {
  CTXRL_CHECK_EQ(static_cast<int>(from.size()), expected) << what;
  for (int i = 0; i < expected; ++i) to[i] = static_cast<float>(from[i]);
}

}  // namespace

MultiContextReplayBuffer::MultiContextReplayBuffer(const ReplayBufferOptions& options)
    : options_(options) {
  CTXRL_CHECK_GE(options.num_contexts, 1);
  CTXRL_CHECK_GE(options.observation_dim, 1);
  CTXRL_CHECK_GE(options.action_dim, 1);
  CTXRL_CHECK_GE(options.window, 0);
  CTXRL_CHECK_GT(options.capacity_per_context, options.window);
  CTXRL_CHECK(options.contexts.empty() ||
              static_cast<int>(options.contexts.size()) == options.num_contexts)
      << options.contexts.size() << " context rows for " << options.num_contexts << " rings";
  for (const std::vector<double>& context : options.contexts) {
    CTXRL_CHECK(!context.empty() && context.size() == options.contexts[0].size())
        << "context rows of widths " << context.size() << " and " << options.contexts[0].size();
  }
  rings_.resize(options.num_contexts);
  const int64_t n = options.capacity_per_context;
  for (Ring& ring : rings_) {
    ring.observations.resize(n * options.observation_dim);
    ring.actions.resize(n * options.action_dim);
    ring.rewards.resize(n);
    ring.next_observations.resize(n * options.observation_dim);
    ring.discounts.resize(n);
    ring.firsts.resize(n);
  }
}

absl::StatusOr<std::unique_ptr<MultiContextReplayBuffer>> MultiContextReplayBuffer::Create(
    const ReplayBufferOptions& options) {
  // Probe for the whole storage at once: a failed allocation inside the constructor would end
  // the process with no word of what was asked for. (Memory the kernel overcommits can still
  // run out later; this catches what the address space or a limit refuses.) Per slot: the
  // observation and next observation, the action, reward, discount and first flag. Counted
  // in double: a mistyped capacity must not overflow into a small number.
  const double floats_per_slot = 2.0 * options.observation_dim + options.action_dim + 3;
  const double bytes = static_cast<double>(options.num_contexts) *
                       static_cast<double>(options.capacity_per_context) * floats_per_slot *
                       sizeof(float);
  void* probe = bytes < 1e18 ? std::malloc(static_cast<size_t>(bytes)) : nullptr;
  if (probe == nullptr) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "the replay buffer needs ", bytes, " bytes (", options.num_contexts, " contexts x ",
        options.capacity_per_context, " transitions x ", floats_per_slot * sizeof(float),
        " bytes), which cannot be allocated"));
  }
  std::free(probe);
  return std::make_unique<MultiContextReplayBuffer>(options);
}

int64_t MultiContextReplayBuffer::Oldest(const Ring& ring) const {
  return std::max<int64_t>(0, ring.written - options_.capacity_per_context);
}

void MultiContextReplayBuffer::Write(Ring& ring, const TransitionView& slot, bool is_transition) {
  const int64_t position = ring.written % options_.capacity_per_context;
  const int o = options_.observation_dim, a = options_.action_dim;
  CopyToFloat(slot.observation, &ring.observations[position * o], o, "observation size");
  CopyToFloat(slot.action, &ring.actions[position * a], a, "action size");
  CopyToFloat(slot.next_observation, &ring.next_observations[position * o], o,
              "next_observation size");
  ring.rewards[position] = static_cast<float>(slot.reward);
  ring.discounts[position] = static_cast<float>(slot.discount);
  ring.firsts[position] = slot.first ? 1.0f : 0.0f;
  if (is_transition) ring.transitions.push_back(ring.written);
  ++ring.written;
  // forget transitions whose own slot was just overwritten
  const int64_t oldest = Oldest(ring);
  while (!ring.transitions.empty() && ring.transitions.front() < oldest) {
    ring.transitions.pop_front();
  }
}

void MultiContextReplayBuffer::StartEpisode(int context,
                                            absl::Span<const double> first_observation) {
  CTXRL_CHECK(context >= 0 && context < options_.num_contexts) << "context " << context;
  CTXRL_CHECK_EQ(static_cast<int>(first_observation.size()), options_.observation_dim);
  Ring& ring = rings_[context];
  ring.started = true;
  // padding tokens: s = s' = first observation, a = 0, r = 0 (DMASH's deque initialisation)
  const std::vector<double> zeros(options_.action_dim, 0.0);
  for (int k = 0; k < options_.window; ++k) {
    Write(ring, {first_observation, zeros, 0.0, first_observation, 1.0, /*first=*/k == 0}, false);
  }
}

void MultiContextReplayBuffer::StartEpisode(int context,
                                            const std::vector<TransitionView>& warm_up) {
  CTXRL_CHECK(context >= 0 && context < options_.num_contexts) << "context " << context;
  CTXRL_CHECK_EQ(static_cast<int>(warm_up.size()), options_.window) << "warm-up length";
  Ring& ring = rings_[context];
  ring.started = true;
  for (const TransitionView& slot : warm_up) Write(ring, slot, false);
}

void MultiContextReplayBuffer::Add(int context, const TransitionView& transition) {
  CTXRL_CHECK(context >= 0 && context < options_.num_contexts) << "context " << context;
  Ring& ring = rings_[context];
  CTXRL_CHECK(ring.started) << "Add before StartEpisode in context " << context;
  Write(ring, transition, true);
}

int64_t MultiContextReplayBuffer::NumSampleable(int context) const {
  CTXRL_CHECK(context >= 0 && context < options_.num_contexts) << "context " << context;
  const Ring& ring = rings_[context];
  // a transition is sampleable while the first slot of its window is still stored
  const int64_t first_valid = Oldest(ring) + options_.window;
  auto it = std::lower_bound(ring.transitions.begin(), ring.transitions.end(), first_valid);
  return ring.transitions.end() - it;
}

bool MultiContextReplayBuffer::CanSample() const {
  for (int c = 0; c < options_.num_contexts; ++c) {
    if (NumSampleable(c) == 0) return false;
  }
  return true;
}

void MultiContextReplayBuffer::CopySlot(const Ring& ring, int64_t absolute, float* obs, float* act,
                                        float* rew, float* next_obs, float* first,
                                        float* disc) const {
  const int64_t position = absolute % options_.capacity_per_context;
  const int o = options_.observation_dim, a = options_.action_dim;
  std::memcpy(obs, &ring.observations[position * o], sizeof(float) * o);
  std::memcpy(act, &ring.actions[position * a], sizeof(float) * a);
  std::memcpy(next_obs, &ring.next_observations[position * o], sizeof(float) * o);
  *rew = ring.rewards[position];
  *first = ring.firsts[position];
  if (disc != nullptr) *disc = ring.discounts[position];
}

TransitionBatch MultiContextReplayBuffer::Sample(int batch_per_context, Rng& rng) const {
  CTXRL_CHECK_GE(batch_per_context, 1);
  CTXRL_CHECK(CanSample()) << "Sample before every context holds a sampleable transition";
  const int o = options_.observation_dim, a = options_.action_dim, k = options_.window;
  const int64_t b = static_cast<int64_t>(options_.num_contexts) * batch_per_context;
  TransitionBatch batch;
  batch.observations = tensor::Tensor::Empty({b, o});
  batch.actions = tensor::Tensor::Empty({b, a});
  batch.rewards = tensor::Tensor::Empty({b, 1});
  batch.next_observations = tensor::Tensor::Empty({b, o});
  batch.discounts = tensor::Tensor::Empty({b, 1});
  batch.firsts = tensor::Tensor::Empty({b, 1});
  batch.context_indices.resize(b);
  const int64_t context_dim =
      options_.contexts.empty() ? 0 : static_cast<int64_t>(options_.contexts[0].size());
  if (context_dim > 0) batch.contexts = tensor::Tensor::Empty({b, context_dim});
  if (k > 0) {
    batch.window_observations = tensor::Tensor::Empty({b, k, o});
    batch.window_actions = tensor::Tensor::Empty({b, k, a});
    batch.window_rewards = tensor::Tensor::Empty({b, k, 1});
    batch.window_next_observations = tensor::Tensor::Empty({b, k, o});
    batch.window_firsts = tensor::Tensor::Empty({b, k, 1});
  }
  int64_t row = 0;
  for (int c = 0; c < options_.num_contexts; ++c) {
    const Ring& ring = rings_[c];
    const int64_t available = NumSampleable(c);
    const int64_t first = static_cast<int64_t>(ring.transitions.size()) - available;
    for (int j = 0; j < batch_per_context; ++j, ++row) {
      const int64_t t = ring.transitions[first + rng.UniformInt(available)];
      batch.context_indices[row] = c;
      for (int64_t i = 0; i < context_dim; ++i) {
        batch.contexts[row * context_dim + i] = static_cast<float>(options_.contexts[c][i]);
      }
      CopySlot(ring, t, batch.observations.data() + row * o, batch.actions.data() + row * a,
               batch.rewards.data() + row, batch.next_observations.data() + row * o,
               batch.firsts.data() + row, batch.discounts.data() + row);
      // the window: slots t-K .. t-1, all inside t's episode record by construction
      for (int i = 0; i < k; ++i) {
        const int64_t w = row * k + i;
        CopySlot(ring, t - k + i, batch.window_observations.data() + w * o,
                 batch.window_actions.data() + w * a, batch.window_rewards.data() + w,
                 batch.window_next_observations.data() + w * o, batch.window_firsts.data() + w,
                 nullptr);
      }
    }
  }
  return batch;
}

namespace {

// The first `count` floats of `values` as bytes.
void ToBytes(const std::vector<float>& values, int64_t count, std::string* out) {
  out->assign(reinterpret_cast<const char*>(values.data()),
              static_cast<size_t>(count) * sizeof(float));
}

}  // namespace

void MultiContextReplayBuffer::SaveState(ReplayBufferState* state) const {
  state->Clear();
  const int o = options_.observation_dim, a = options_.action_dim;
  for (const Ring& ring : rings_) {
    ReplayRingState* r = state->add_rings();
    const int64_t slots = std::min(ring.written, options_.capacity_per_context);
    r->set_written(ring.written);
    r->set_started(ring.started);
    ToBytes(ring.observations, slots * o, r->mutable_observations());
    ToBytes(ring.actions, slots * a, r->mutable_actions());
    ToBytes(ring.rewards, slots, r->mutable_rewards());
    ToBytes(ring.next_observations, slots * o, r->mutable_next_observations());
    ToBytes(ring.discounts, slots, r->mutable_discounts());
    ToBytes(ring.firsts, slots, r->mutable_firsts());
    r->mutable_transitions()->Add(ring.transitions.begin(), ring.transitions.end());
  }
}

absl::Status MultiContextReplayBuffer::RestoreState(const ReplayBufferState& state) {
  if (state.rings_size() != options_.num_contexts) {
    return absl::InvalidArgumentError(absl::StrCat("replay state has ", state.rings_size(),
                                                   " rings; this buffer has ",
                                                   options_.num_contexts));
  }
  const int64_t o = options_.observation_dim, a = options_.action_dim;
  // check every ring first: nothing changes unless all of them fit
  for (int c = 0; c < state.rings_size(); ++c) {
    const ReplayRingState& r = state.rings(c);
    if (r.written() < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("replay state ring ", c, " has written = ", r.written()));
    }
    const int64_t slots = std::min(r.written(), options_.capacity_per_context);
    const std::pair<const std::string*, int64_t> fields[] = {
        {&r.observations(), slots * o}, {&r.actions(), slots * a},
        {&r.rewards(), slots},          {&r.next_observations(), slots * o},
        {&r.discounts(), slots},        {&r.firsts(), slots}};
    for (const auto& [bytes, count] : fields) {
      if (bytes->size() != static_cast<size_t>(count) * sizeof(float)) {
        return absl::InvalidArgumentError(absl::StrCat(
            "replay state ring ", c, " has an array of ", bytes->size(), " bytes; expected ",
            count * static_cast<int64_t>(sizeof(float)), " for ", slots, " slots"));
      }
    }
    int64_t previous = std::max<int64_t>(0, r.written() - options_.capacity_per_context) - 1;
    for (int64_t t : r.transitions()) {
      if (t <= previous || t >= r.written()) {
        return absl::InvalidArgumentError(absl::StrCat(
            "replay state ring ", c, " lists transition ", t,
            " out of order or outside its live slots (written ", r.written(), ")"));
      }
      previous = t;
    }
  }
  for (int c = 0; c < state.rings_size(); ++c) {
    const ReplayRingState& r = state.rings(c);
    Ring& ring = rings_[static_cast<size_t>(c)];
    ring.written = r.written();
    ring.started = r.started();
    const std::pair<const std::string*, std::vector<float>*> fields[] = {
        {&r.observations(), &ring.observations}, {&r.actions(), &ring.actions},
        {&r.rewards(), &ring.rewards},           {&r.next_observations(), &ring.next_observations},
        {&r.discounts(), &ring.discounts},       {&r.firsts(), &ring.firsts}};
    for (const auto& [bytes, values] : fields) {
      if (!bytes->empty()) std::memcpy(values->data(), bytes->data(), bytes->size());
    }
    ring.transitions.assign(r.transitions().begin(), r.transitions().end());
  }
  return absl::OkStatus();
}

}  // namespace ctxrl::rl
