#include "eval/synthetic_results.h"

#include <cctype>
#include <cmath>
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

// The registry name of a paper name: "DMA*-SH" -> "dma_star_sh", "DMA-Pearl" -> "dma_pearl".
std::string RegistryName(const std::string& method) {
  std::string name;
  for (char c : method) {
    if (c == '*') {
      name += "_star";
    } else if (c == '-' || c == ' ') {
      name += '_';
    } else if (std::isalnum(static_cast<unsigned char>(c))) {
      name += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  return name;
}

// SAC's diagnostics every 1000 updates: losses falling with the updates, faster for better
// methods, with a little noise from its own stream.
void AddDiagnostics(results::RunResult& run, double skill, int64_t total_steps, Rng rng) {
  const char* names[] = {"critic_loss", "critic1_loss", "critic2_loss", "q1",
                         "target",      "actor_loss",   "entropy",      "alpha",
                         "alpha_loss",  "method_loss"};
  results::TrainingDiagnostics* diagnostics = run.mutable_diagnostics();
  for (const char* name : names) diagnostics->add_names(name);
  // as DMA*-SH runs written before the critics' terms were measured apart: not measured
  const bool shared_adapter = run.method() == "DMA*-SH";
  for (int64_t update = 1000; update <= total_steps; update += 1000) {
    const double t = static_cast<double>(update) / static_cast<double>(total_steps);
    const double decay = std::exp(-3.0 * skill * t);
    const double noise = 1.0 + 0.05 * rng.Normal();
    const double critic = 2.0 * decay * noise;
    const double q1 = 40.0 * skill * t;
    diagnostics->add_updates(update);
    for (double value : {critic, shared_adapter ? std::nan("") : critic / 2,
                         shared_adapter ? std::nan("") : critic / 2, q1, q1 + critic / 4, -q1,
                         -1.0 + 0.5 * decay, 0.5 * decay + 0.01, -0.1 * decay * noise,
                         run.method() == "DR" ? 0.0 : 0.01 * decay * noise}) {
      diagnostics->add_values(value);
    }
  }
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
  const int64_t total_steps = int64_t{5000} * options.evaluations;
  // a RunConfig as contextual/train_main.cc writes it: one field per line
  run.set_config_text(absl::StrCat("name: \"", RegistryName(run.method()),
                                   "\"\nschedule {\n  learning_starts: ", options.learning_starts,
                                   "\n  total_steps: ", total_steps, "\n}\nevaluation {\n",
                                   "  every: 5000\n  episodes: ", options.episodes, "\n}\n"));
  const results::ContextSet sets[] = {results::CONTEXT_SET_TRAIN, results::CONTEXT_SET_EVAL_IN,
                                      results::CONTEXT_SET_EVAL_OUT};
  const double set_penalty[] = {0.0, 0.1, 0.2};
  // the evaluation sets' masses: between the training ones, and beyond them
  const double mass_offset[] = {0.0, 0.125, 0.25 * options.contexts};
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
        mass->set_value(0.5 + 0.25 * c + mass_offset[s]);
        results::ContextValue* factor = context->add_values();
        factor->set_name("actuator_factor");
        factor->set_value(c % 2 == 0 ? 1.0 : -1.0);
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
  if (options.diagnostics) {
    AddDiagnostics(run, skill, total_steps,
                   Rng(options.seed)
                       .Fork(StableHash(env) ^ 0xd1a9)
                       .Fork(static_cast<uint64_t>(method_index * 1000 + seed)));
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
      for (int seed = options.first_seed; seed < options.first_seed + options.seeds; ++seed) {
        CTXRL_RETURN_IF_ERROR(
            results::WriteRunResultToDir(MakeSyntheticRun(env, m, seed, options), dir).status());
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace ctxrl::eval
