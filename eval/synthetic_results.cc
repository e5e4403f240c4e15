#include "eval/synthetic_results.h"

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "eval/statistics.h"
#include "results/results.pb.h"
#include "results/results_io.h"

namespace ctxrl::eval {
namespace {

// FNV-1a: a stable hash (std::hash may change between library versions)
uint64_t StableHash(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

results::RunResult MakeSyntheticRun(const std::string& env, int method_index, int64_t seed,
                           const SyntheticOptions& options) {
  const int num_methods = static_cast<int>(options.methods.size());
  CTXRL_CHECK(method_index >= 0 && method_index < num_methods) << "method " << method_index;
  absl::StatusOr<NormalizationBounds> bounds = BoundsForEnv(env);
  CTXRL_CHECK(bounds.ok()) << bounds.status().ToString();
  const double skill =
      0.3 + (num_methods > 1 ? 0.5 * method_index / static_cast<double>(num_methods - 1) : 0.0);
  // one stream per run, whatever else is generated
  Rng rng = Rng(options.seed)
                .Fork(StableHash(env))
                .Fork(static_cast<uint64_t>(method_index * 1000 + seed));

  results::RunResult run;
  run.set_env(env);
  run.set_method(options.methods[static_cast<size_t>(method_index)]);
  run.set_seed(seed);
  run.set_config_text(
      absl::StrCat("env: \"", env, "\" method: \"", run.method(), "\" seed: ", seed));
  const results::ContextSet sets[] = {results::CONTEXT_SET_TRAIN, results::CONTEXT_SET_EVAL_IN,
                                      results::CONTEXT_SET_EVAL_OUT};
  const double set_penalty[] = {0.0, 0.1, 0.2};
  for (int e = 0; e < options.evaluations; ++e) {
    results::Evaluation* evaluation = run.add_evaluations();
    evaluation->set_step(int64_t{5000} * (e + 1));
    const double progress = static_cast<double>(e + 1) / options.evaluations;
    for (int s = 0; s < 3; ++s) {
      results::SetEvaluation* set = evaluation->add_sets();
      set->set_set(sets[s]);
      for (int c = 0; c < options.contexts; ++c) {
        results::ContextReturns* context = set->add_contexts();
        context->set_context_index(c);
        results::ContextValue* mass = context->add_values();
        mass->set_name("mass");
        mass->set_value(0.5 + 0.25 * c);
        for (int k = 0; k < options.episodes; ++k) {
          const double fraction =
              progress * (skill - set_penalty[s]) + options.noise * rng.Normal();
          context->add_episode_returns(bounds->lower + fraction * (bounds->upper - bounds->lower));
        }
      }
    }
    results::LearningCurvePoint* point = run.add_learning_curve();
    point->set_step(evaluation->step());
    point->set_mean_episode_return(progress * skill * bounds->upper);
  }
  if (options.representation) {
    constexpr int kZDim = 8;
    results::RepresentationSamples* samples = run.add_representations();
    samples->set_step(int64_t{5000} * options.evaluations);
    samples->set_set(results::CONTEXT_SET_TRAIN);
    samples->set_z_dim(kZDim);
    samples->add_context_names("mass");
    samples->add_context_names("actuator_factor");
    const double spread = 1.0 - 0.8 * skill;  // better methods: tighter clusters
    for (int c = 0; c < options.contexts; ++c) {
      const double mass = 0.5 + 0.25 * c;
      const double factor = c % 2 == 0 ? 1.0 : -1.0;
      for (int k = 0; k < options.z_samples; ++k) {
        for (int d = 0; d < kZDim; ++d) {
          // a fixed linear image of the context, plus noise
          const double signal = (d % 2 == 0 ? 4.0 * mass : 2.0 * factor) * (1.0 + 0.1 * d);
          samples->add_z(static_cast<float>(signal + spread * rng.Normal()));
        }
        samples->add_context_index(c);
        samples->add_context_values(mass);
        samples->add_context_values(factor);
      }
    }
  }
  run.set_wall_time_seconds(60.0 + seed);
  run.set_ctxrl_version("synthetic");
  run.set_ctxrl_commit("none");
  run.set_complete(true);
  return run;
}

absl::Status WriteSyntheticResults(const std::string& dir, const SyntheticOptions& options) {
  for (const std::string& env : options.envs) {
    for (int m = 0; m < static_cast<int>(options.methods.size()); ++m) {
      for (int seed = 0; seed < options.seeds; ++seed) {
        CTXRL_RETURN_IF_ERROR(
            results::WriteRunResultToDir(MakeSyntheticRun(env, m, seed, options), dir).status());
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace ctxrl::eval
