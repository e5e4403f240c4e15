// File: tests/di_learning.h
//
// The CI-sized budget on which the learning tests compare context methods on DI, the double
// integrator whose actuator factor ±1 makes its contexts non-overlapping (paper §5.3): the
// paper's 20 training contexts and batch (12 per context = 240), 2 000 random vector steps
// (paper 5 000) and 30 000 training steps (paper 100 000), one update each; the reference
// code's learning rates (critic and temperature 1e-3, actor 3e-4), with which SAC finds DI's
// sparse goal within this budget (Table 3's 3e-4 does not); networks narrowed to 64
// (kCiNetworkWidth below; Table 3: 256), where the method still learns; a deterministic
// evaluation of all three sets every 5 000 steps, 2 episodes per context (paper 10), and a run
// scored as the protocol scores it: the better of its last two evaluations (docs/protocol.md),
// since at this learning rate a policy that has solved DI can dip in one evaluation.
// The measurements behind these choices: docs/learning_tests.md.
//
// What "learned" means. A policy that sees neither the context nor any history (DR) acts the
// same in mirrored contexts, so it can reach the goal in the contexts of one action-factor
// sign at most: 11 of DI's 20 training contexts, i.e. an AER
// below 11/20 · 90 ≈ 50 (a return is the steps spent within 0.1 of the goal out of 100, and
// the fastest corner-to-goal path takes ~10 of them). kBeyondAnyUnawarePolicy sits above that
// bound.
//
// Why a majority of seeds. At this budget one seed's outcome is bimodal: a run that has found the
// goal under both actuator signs scores ~75, one that has found it under one sign so far ~45. Which
// of the two a seed gives moves with any change of rounding (a reordered sum in a product, Adam's
// square root), so a single-seed test would fail on numerically equal code. The learning tests
// therefore train seeds 0, 1, 2 and ask that most of them learn; they stop as soon as the
// majority is decided, so a method that learns costs two runs. The tests whose method needs wider
// networks to learn within the budget (Concat 256, DMA*-SH 128) train seed 0 alone: two such runs
// each would not fit CI on a slow machine, and their comments say so.
#ifndef CTXRL_TESTS_DI_LEARNING_H_
#define CTXRL_TESTS_DI_LEARNING_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "results/results.pb.h"

namespace ctxrl::testing {

inline constexpr double kBeyondAnyUnawarePolicy = 55.0;
inline constexpr int kLearningSeeds = 3;

// The learning tests' networks: actor, critics and dynamics model of two hidden layers of 64
// (Table 3: 256), adapters of bottleneck 64 / 8 = 8 (the paper's ratio, 256 / 32); hypernetworks
// and context encoder keep the paper's sizes. The tests then fit CI, and DA and DMA* still learn
// DI within the budget (Concat and DMA*-SH did not: their tests say what they use).
inline constexpr int kCiNetworkWidth = 64;

// The budget above; tests that check something other than learning shorten it.
struct DiBudget {
  // "di", or "di_friction": the same budget on DI's friction variant
  std::string env = "di";
  int learning_starts = 2000;
  int total_steps = 30000;
  int eval_every = 5000;  // capped at total_steps
  int eval_episodes = 2;
  int gemm_threads = 1;  // ExecutionConfig.gemm_threads
  // Hidden width of actor, critics and dynamics model (two layers each), the adapters'
  // bottleneck a width / 8; 0 keeps the preset's (Table 3's 256, and 32).
  int network_width = kCiNetworkWidth;
  int seed = 0;
  // Training diagnostics every this many updates (0: SacConfig's default), and their CSV file
  // (empty: none).
  int diagnostics_every = 0;
  std::string diagnostics_path;
  // Where the final agent's checkpoint goes (empty: nowhere).
  std::string checkpoint_path;
};

// The budget above with the preset's networks (network_width 0).
inline DiBudget PaperNetworks() {
  DiBudget budget;
  budget.network_width = 0;
  return budget;
}

// Trains `method` (a registry name, with its preset and the overrides above, then
// `method_overrides`, MethodConfig text) on budget.env with `budget`, evaluating every
// budget.eval_every steps; prints the result table and returns the run.
absl::StatusOr<results::RunResult> TrainOnDi(const std::string& method,
                                             const std::string& method_overrides = "",
                                             const DiBudget& budget = DiBudget());

// The AER of the final evaluation on `set`.
double FinalAer(const results::RunResult& run, results::ContextSet set);

// The run's score on `set`: the better AER of its last two evaluations (results::RunScore).
double Score(const results::RunResult& run, results::ContextSet set);

// The training-set scores (Score) of `method` (as in TrainOnDi) for seeds 0, 1, … in order,
// trained until more than half of `num_seeds` runs are on one side of `threshold`; budget.seed is
// ignored.
absl::StatusOr<std::vector<double>> TrainSeedsUntilMajority(const std::string& method,
                                                            const std::string& method_overrides,
                                                            int num_seeds, double threshold,
                                                            DiBudget budget = DiBudget());

// How many of `aers` exceed `threshold`.
int CountAbove(const std::vector<double>& aers, double threshold);

// "a / b / c", for failure messages
std::string AersBySeed(const std::vector<double>& aers);

}  // namespace ctxrl::testing

#endif  // CTXRL_TESTS_DI_LEARNING_H_
