// File: eval/synthetic_results.h (testonly)
//
// Synthetic RunResults with a known ordering of methods, for tests of the report and of
// //eval:aggregate. Method k of `methods` reaches a fraction 0.3 + 0.5 k / (M - 1) of each
// env's upper return bound (minus 0.1 on eval_in, 0.2 on eval_out), plus seeded noise;
// the learning curve rises linearly to that level. When `representation` is set, z
// clusters by context with a spread that shrinks with k, and z is a noisy linear map of
// the true context (so the probe R^2 rises with k). Each context has two parameters, mass
// (0.5 + 0.25 c on train, shifted on the evaluation sets) and actuator_factor (+1, -1 by turns);
// config_text is a contextual.RunConfig with the run's budget and the method's registry name
// ("DMA*-SH" -> dma_star_sh); with `diagnostics`, the run carries SAC's training diagnostics
// every 1000 updates, falling losses and alpha (NaN critic1/critic2 losses for DMA*-SH, as the
// real agent reports).
//
//   SyntheticOptions options;
//   CTXRL_RETURN_IF_ERROR(WriteSyntheticResults("/tmp/results", options));
#ifndef CTXRL_EVAL_SYNTHETIC_RESULTS_H_
#define CTXRL_EVAL_SYNTHETIC_RESULTS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "results/results.pb.h"

namespace ctxrl::eval {

struct SyntheticOptions {
  // Environments (names BoundsForEnv knows) and methods, in skill order (worst first).
  std::vector<std::string> envs = {"di", "ode", "cartpole"};
  std::vector<std::string> methods = {"DR", "DMA", "DMA*-SH"};
  int seeds = 5;
  // WriteSyntheticResults writes seeds first_seed .. first_seed + seeds - 1.
  int first_seed = 0;
  // Evaluations per run, every 5000 vector steps: total_steps is 5000 x evaluations.
  int evaluations = 4;
  // The budget's random-action steps, written into config_text.
  int64_t learning_starts = 1000;
  // Context instances per set, and episodes per context.
  int contexts = 4;
  int episodes = 2;
  // Standard deviation of the per-episode noise, as a fraction of the upper bound.
  double noise = 0.05;
  // Attach z samples (z_samples per context, z_dim 8, 2 true context factors).
  bool representation = true;
  int z_samples = 50;
  // Attach training diagnostics.
  bool diagnostics = true;
  uint64_t seed = 0;
};

// The run of env, methods[method_index], seed. REQUIRES: method_index in range and env
// known to BoundsForEnv.
results::RunResult MakeSyntheticRun(const std::string& env, int method_index, int64_t seed,
                                    const SyntheticOptions& options);

// Writes every (env, method, seed) run into `dir` (which must exist) with
// WriteRunResultToDir. Errors as WriteFileAtomically.
absl::Status WriteSyntheticResults(const std::string& dir, const SyntheticOptions& options);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_SYNTHETIC_RESULTS_H_
