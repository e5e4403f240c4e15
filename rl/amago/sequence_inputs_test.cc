#include "rl/amago/sequence_inputs.h"

#include <vector>

#include "gtest/gtest.h"
#include "rl/acting_windows.h"
#include "rl/replay_buffer.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {
namespace {

using tensor::Tensor;

constexpr int kObs = 2, kAct = 1, kWindow = 4;
constexpr int kIn = kObs + 1 + kAct;

// Transition t of a trajectory: s_t = (t, -t), a_t = 0.1 (t + 1), r_t = 100 + t, s'_t = s_{t+1}:
// every value names its step, so a shifted input is visible.
struct Step {
  std::vector<double> s, a, s_next;
  double r;
};
Step Transition(int t) {
  return {{double(t), -double(t)}, {0.1 * (t + 1)}, {double(t + 1), -double(t + 1)}, 100.0 + t};
}

// One replay row: the window holds transitions t0 .. t0 + K - 1, the sampled one t0 + K;
// `firsts` flags transitions (by index j in 0..K) that start an episode.
TransitionBatch ReplayRow(int t0, const std::vector<int>& firsts) {
  TransitionBatch batch;
  batch.observations = Tensor::Empty({1, kObs});
  batch.actions = Tensor::Empty({1, kAct});
  batch.rewards = Tensor::Empty({1, 1});
  batch.next_observations = Tensor::Empty({1, kObs});
  batch.discounts = Tensor::Full({1, 1}, 1.0f);
  batch.firsts = Tensor::Zeros({1, 1});
  batch.window_observations = Tensor::Empty({1, kWindow, kObs});
  batch.window_actions = Tensor::Empty({1, kWindow, kAct});
  batch.window_rewards = Tensor::Empty({1, kWindow, 1});
  batch.window_next_observations = Tensor::Empty({1, kWindow, kObs});
  batch.window_firsts = Tensor::Zeros({1, kWindow, 1});
  for (int j = 0; j <= kWindow; ++j) {
    const Step step = Transition(t0 + j);
    const bool last = j == kWindow;
    float* s = last ? batch.observations.data() : batch.window_observations.data() + j * kObs;
    float* n = last ? batch.next_observations.data()
                    : batch.window_next_observations.data() + j * kObs;
    float* a = last ? batch.actions.data() : batch.window_actions.data() + j * kAct;
    for (int i = 0; i < kObs; ++i) {
      s[i] = static_cast<float>(step.s[i]);
      n[i] = static_cast<float>(step.s_next[i]);
    }
    a[0] = static_cast<float>(step.a[0]);
    (last ? batch.rewards[0] : batch.window_rewards[j]) = static_cast<float>(step.r);
  }
  for (int j : firsts) (j == kWindow ? batch.firsts[0] : batch.window_firsts[j]) = 1.0f;
  return batch;
}

ActionScaling Unit() { return ActionScaling::FromBounds({-1.0}, {1.0}); }

std::vector<float> StepInput(const Tensor& inputs, int64_t row, int64_t steps, int64_t p) {
  const float* x = inputs.data() + (row * steps + p) * kIn;
  return {x, x + kIn};
}

TEST(SequenceInputsTest, PreviousActionAndRewardAreThoseOfTheStepBefore) {
  const int t0 = 10;
  const ReplaySequences seq = MakeReplaySequences(ReplayRow(t0, {}), Unit());
  ASSERT_EQ(seq.inputs.shape(), tensor::Shape({1, kWindow + 2, kIn}));
  // step 0: s_{t0} with zeros (the token before the window is not stored)
  EXPECT_EQ(StepInput(seq.inputs, 0, kWindow + 2, 0),
            (std::vector<float>{float(t0), -float(t0), 0.0f, 0.0f}));
  // step p in 1..K: [s_p, r_{p-1}, a_{p-1}], transition p - 1's reward and action
  for (int p = 1; p <= kWindow; ++p) {
    const Step before = Transition(t0 + p - 1);
    const Step now = Transition(t0 + p);
    EXPECT_EQ(StepInput(seq.inputs, 0, kWindow + 2, p),
              (std::vector<float>{float(now.s[0]), float(now.s[1]), float(before.r),
                                  float(before.a[0])}))
        << "step " << p;
  }
  // step K + 1: the sampled transition's next state, its reward and action
  const Step sampled = Transition(t0 + kWindow);
  EXPECT_EQ(StepInput(seq.inputs, 0, kWindow + 2, kWindow + 1),
            (std::vector<float>{float(sampled.s_next[0]), float(sampled.s_next[1]),
                                float(sampled.r), float(sampled.a[0])}));
  // transition j's action and reward are its own
  for (int j = 0; j <= kWindow; ++j) {
    EXPECT_FLOAT_EQ(seq.actions[j], static_cast<float>(Transition(t0 + j).a[0]));
    EXPECT_FLOAT_EQ(seq.rewards[j], static_cast<float>(Transition(t0 + j).r));
    EXPECT_EQ(seq.valid[j], 1.0f);
    EXPECT_EQ(seq.keep[j], j == 0 ? 0.0f : 1.0f);
  }
}

TEST(SequenceInputsTest, AnEpisodeStartZeroesItsPreviousInputsResetsAndMasksWhatCameBefore) {
  // transition 2 of the row starts the sampled transition's episode (after a warm-up)
  const ReplaySequences seq = MakeReplaySequences(ReplayRow(0, {0, 2}), Unit());
  const int64_t steps = kWindow + 2;
  const std::vector<float> start = StepInput(seq.inputs, 0, steps, 2);
  EXPECT_EQ(start, (std::vector<float>{2.0f, -2.0f, 0.0f, 0.0f}));
  EXPECT_EQ(seq.keep[2], 0.0f);
  EXPECT_EQ(seq.keep[3], 1.0f);
  // the warm-up transitions 0 and 1 do not train (transition 1's target would cross the reset)
  EXPECT_EQ(seq.valid[0], 0.0f);
  EXPECT_EQ(seq.valid[1], 0.0f);
  for (int j = 2; j <= kWindow; ++j) EXPECT_EQ(seq.valid[j], 1.0f) << j;
  EXPECT_EQ(seq.step_valid[1], 0.0f);
  EXPECT_EQ(seq.step_valid[kWindow + 1], 1.0f);
  // inside the episode, discounts are 1; the sampled transition keeps its stored one
  EXPECT_EQ(seq.discounts[2], 1.0f);
}

TEST(SequenceInputsTest, ActingInputsAreTheTrainingInputsOfTheTransitionAboutToBeTaken) {
  // an episode whose first transition is t = 0; act at step 6 with the window of t = 2..5
  ActingWindows windows(1, kWindow, kObs, kAct);
  const Step first = Transition(0);
  windows.Pad(0, first.s);
  std::vector<Step> steps;
  for (int t = 0; t < 7; ++t) steps.push_back(Transition(t));
  for (int t = 0; t < 6; ++t) {
    windows.Push(0, {steps[t].s, steps[t].a, steps[t].r, steps[t].s_next, 1.0, t == 0});
  }
  TransitionBatch inputs;
  inputs.observations = Tensor::FromVector(
      {1, kObs}, std::vector<float>{float(steps[6].s[0]), float(steps[6].s[1])});
  windows.Fill(inputs);
  const ActingSequences acting = MakeActingSequences(inputs, Unit());
  EXPECT_EQ(acting.starts[0], 0);
  // the replay row of transition 6 (window 2..5)
  const ReplaySequences replay = MakeReplaySequences(ReplayRow(2, {}), Unit());
  for (int p = 0; p <= kWindow; ++p) {
    EXPECT_EQ(StepInput(acting.inputs, 0, kWindow + 1, p),
              StepInput(replay.inputs, 0, kWindow + 2, p))
        << "step " << p;
    EXPECT_EQ(acting.keep[p], replay.keep[p]) << p;
  }
}

TEST(SequenceInputsTest, ActingDetectsEpisodeStartsAfterAResetOrOnPadding) {
  ActingWindows windows(2, kWindow, kObs, kAct);
  const Step a = Transition(0);
  // instance 0: only padding (an episode's first step without warm-up)
  windows.Pad(0, a.s);
  // instance 1: a warm-up of K steps, then a reset to a new first state
  windows.Pad(1, a.s);
  for (int t = 0; t < kWindow; ++t) {
    const Step s = Transition(t);
    windows.Push(1, {s.s, s.a, s.r, s.s_next, 1.0, t == 0});
  }
  TransitionBatch inputs;
  inputs.observations = Tensor::FromVector({2, kObs}, std::vector<float>{0, 0, 50, 50});
  windows.Fill(inputs);
  const ActingSequences acting = MakeActingSequences(inputs, Unit());
  EXPECT_EQ(acting.starts, (std::vector<char>{1, 1}));
  for (int i = 0; i < 2; ++i) {
    const std::vector<float> x = StepInput(acting.inputs, i, kWindow + 1, kWindow);
    EXPECT_EQ(x[2], 0.0f);  // no previous reward or action at an episode's first step
    EXPECT_EQ(x[3], 0.0f);
    EXPECT_EQ(acting.keep[i * (kWindow + 1) + kWindow], 0.0f);
  }
}

TEST(SequenceInputsTest, ActionsAreNormalisedByTheEnvBounds) {
  const ActionScaling scaling = ActionScaling::FromBounds({0.0}, {4.0});
  EXPECT_FLOAT_EQ(scaling.Normalize(0.0f, 0), -1.0f);
  EXPECT_FLOAT_EQ(scaling.Normalize(3.0f, 0), 0.5f);
  const ReplaySequences seq = MakeReplaySequences(ReplayRow(0, {}), scaling);
  EXPECT_FLOAT_EQ(seq.actions[0], (0.1f - 2.0f) / 2.0f);
}

}  // namespace
}  // namespace ctxrl::rl::amago
