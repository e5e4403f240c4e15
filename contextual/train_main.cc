// Trains a method (SAC with a context method, or the recurrent Amago agent) on the training
// contexts of an env, evaluates it zero-shot on the three context sets, prints a result table
// and writes the RunResult atomically.
//
//   bazel run //rl:train -- --env=di --method=concat --steps=20000 --seed=0 --out=/tmp/runs
//   bazel run //rl:train -- --env=cartpole --method=da --config='method { sac { critic_learning_rate: 1e-3 } }'
//   bazel run //rl:train -- --env=di --method=dma_star_sh --config='method { encoder { mask_rate: 0.4 } }'
//   bazel run //rl:train -- --env=di --method=amago --config='amago { window: 16 }'
//
// The run's config is a RunConfig (contextual/run_config.proto; docs/experiments.md, "Config
// format"): the method's preset (contextual/presets/<method>.pbtxt), then --config_file over
// it, then --config; the flags below override those when set. A field given replaces the one
// below it, a list replaces the whole list. Texts in the format before the split (a SacConfig
// beside a MethodConfig) still read, converted.
// --out is created if missing. At every evaluation the learner is checkpointed to
// OUT/checkpoints/<env>__<method>__seed<N>.checkpoint and the run's whole state written beside
// it (.state). A run started again on the same OUT — after a crash, kill -9 or a node
// failure — continues from that state (--resume, the default) and writes the RunResult an
// uninterrupted run would, bit for bit; the state is removed once the result is written. On
// an error (e.g. a NaN loss) the run stops with a message naming the loss and step, what it
// evaluated so far is written to OUT marked incomplete, and the checkpoint of its last
// evaluation stays.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/command_line.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "base/text_proto.h"
#include "contextual/registry.h"
#include "contextual/run_config.h"
#include "contextual/run_config.pb.h"
#include "envs/env.h"
#include "results/results_io.h"
#include "rl/trainer.h"

namespace ctxrl::contextual {
namespace {

// --method's help, every registered method named: absl asks for it when it prints the help,
// after static initialisation has registered them all
std::string MethodFlagHelp() {
  return absl::StrCat("method: ", KnownAgentsList(), " (docs/methods.md)");
}

}  // namespace
}  // namespace ctxrl::contextual

ABSL_FLAG(std::string, env, "di",
          "environment: di, di_friction, ode, cartpole, ball_in_cup, walker, reacher_easy, "
          "reacher_hard, cheetah_run, walker2d, hopper");
ABSL_FLAG(std::string, method, "dr", ctxrl::contextual::MethodFlagHelp());
ABSL_FLAG(int64_t, steps, -1,
          "training vector steps after learning_starts (-1: the config's total_steps)");
ABSL_FLAG(int64_t, seed, 0, "run seed, >= 0");
ABSL_FLAG(std::string, out, "",
          "directory for the RunResult, checkpoints in OUT/checkpoints (empty: nothing written)");
ABSL_FLAG(bool, resume, true,
          "continue from the run's state in --out when there is one (false: start afresh)");
ABSL_FLAG(int64_t, pause_at_step, -1,
          "stop after the state is written at the evaluation of this training step, to be "
          "resumed later (-1: never)");
ABSL_FLAG(int64_t, eval_every, -1,
          "evaluate every N training vector steps (-1: the config's eval_every)");
ABSL_FLAG(int, eval_episodes, -1,
          "evaluation episodes per context (-1: the config's eval_episodes)");
ABSL_FLAG(int64_t, learning_starts, -1,
          "vector steps of random actions before training (-1: the config's learning_starts)");
ABSL_FLAG(int, num_train_envs, -1,
          "training contexts, 1..20 (-1: the config's num_train_envs)");
ABSL_FLAG(std::string, train_context, "",
          "train on this one fixed context instead of the training set, e.g. "
          "length=0.5,action_factor=1 (evaluation then uses it alone)");
ABSL_FLAG(std::string, config_file, "",
          "RunConfig file applied over the method's preset, e.g. "
          "contextual/presets/reference_code/dma_star_sh.pbtxt");
ABSL_FLAG(std::string, config, "",
          "RunConfig in protobuf text format, applied over --config_file (a field given here "
          "replaces the file's, a list the whole list), e.g. "
          "'schedule { total_steps: 20000 } method { encoder { mask_rate: 0.4 } }'");
ABSL_FLAG(std::string, method_config, "",
          "gone: a MethodConfig is now part of --config, as 'method { ... }'");
ABSL_FLAG(bool, progress, true, "show a progress line on stderr");
ABSL_FLAG(std::string, label, "",
          "the result's method name, e.g. 'DMA*-SH [mask 0.4]' for a variant (default: the "
          "method's paper name)");

namespace ctxrl::contextual {
namespace {

// Text of `what` (a flag) read as a RunConfig override (any format, docs/experiments.md);
// errors name the flag. The method is the one --method names, whatever the text says.
absl::StatusOr<RunConfig> ReadOverride(absl::string_view what, absl::string_view text) {
  absl::StatusOr<RunConfig> overrides = ReadRunConfig(text);
  if (!overrides.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": ", overrides.status().message()));
  }
  overrides->clear_name();
  return overrides;
}

// The method's preset, then --config_file over it, then --config over that.
absl::StatusOr<RunConfig> LoadConfig(const std::string& method) {
  if (!absl::GetFlag(FLAGS_method_config).empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--method_config is gone: pass its text inside --config, as --config='method { ",
        absl::GetFlag(FLAGS_method_config), " }' (docs/experiments.md, \"Config format\")"));
  }
  CTXRL_ASSIGN_OR_RETURN(RunConfig config, MethodPreset(method));
  const std::string file = absl::GetFlag(FLAGS_config_file);
  if (!file.empty()) {
    CTXRL_ASSIGN_OR_RETURN(std::string contents, ReadFile(file));
    CTXRL_ASSIGN_OR_RETURN(RunConfig from_file,
                           ReadOverride(absl::StrCat("--config_file=", file), contents));
    MergeOverrides(from_file, &config);
  }
  CTXRL_ASSIGN_OR_RETURN(RunConfig overrides,
                         ReadOverride("--config", absl::GetFlag(FLAGS_config)));
  MergeOverrides(overrides, &config);
  return config;
}

// The run's first line (stderr, so stdout stays the result table): what it trains, on what
// budget and threads, and where it writes, so that a long run can be stopped at once if that is
// not what was meant.
std::string RunBanner(const rl::TrainerOptions& options, const std::string& method,
                      const std::string& paper_name, const std::string& out) {
  const rl::ScheduleConfig& schedule = options.schedule;
  const rl::EvaluationConfig& evaluation = options.evaluation;
  const std::string contexts =
      options.train_contexts.empty()
          ? absl::StrCat(schedule.num_train_envs(), " training contexts")
          : absl::StrCat("the one context ", absl::GetFlag(FLAGS_train_context));
  const std::string where =
      out.empty()
          ? "no --out: nothing is written"
          : absl::StrCat("result to ", out, "/",
                         results::RunFileStem(options.env, paper_name,
                                              static_cast<int64_t>(options.seed)),
                         results::kRunResultSuffix, ", checkpoints to ", options.checkpoint_path);
  const std::string episodes = absl::StrCat(
      evaluation.episodes(), evaluation.episodes() == 1 ? " episode" : " episodes");
  return absl::StrCat("run ", options.env, " / ", paper_name, " (", method, ") / seed ",
                      options.seed, ": ", schedule.learning_starts(), " random + ",
                      schedule.total_steps(), " training vector steps on ", contexts,
                      ", evaluated every ", evaluation.every(), " steps on ", episodes,
                      " per context; gemm_threads ", options.execution.gemm_threads(), "; ",
                      where, "\n");
}

absl::Status Run() {
  const std::string method = absl::AsciiStrToLower(absl::GetFlag(FLAGS_method));
  if (absl::GetFlag(FLAGS_seed) < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--seed=", absl::GetFlag(FLAGS_seed), "; expected >= 0"));
  }
  CTXRL_ASSIGN_OR_RETURN(std::string paper_name, PaperName(method));
  if (!absl::GetFlag(FLAGS_label).empty()) paper_name = absl::GetFlag(FLAGS_label);
  CTXRL_ASSIGN_OR_RETURN(RunConfig run_config, LoadConfig(method));
  rl::ScheduleConfig& schedule = *run_config.mutable_schedule();
  rl::EvaluationConfig& evaluation = *run_config.mutable_evaluation();
  if (absl::GetFlag(FLAGS_steps) >= 0) schedule.set_total_steps(absl::GetFlag(FLAGS_steps));
  if (absl::GetFlag(FLAGS_eval_every) >= 0) evaluation.set_every(absl::GetFlag(FLAGS_eval_every));
  if (absl::GetFlag(FLAGS_eval_episodes) >= 0) {
    evaluation.set_episodes(absl::GetFlag(FLAGS_eval_episodes));
  }
  if (absl::GetFlag(FLAGS_learning_starts) >= 0) {
    schedule.set_learning_starts(absl::GetFlag(FLAGS_learning_starts));
  }
  if (absl::GetFlag(FLAGS_num_train_envs) >= 0) {
    schedule.set_num_train_envs(absl::GetFlag(FLAGS_num_train_envs));
  }
  CTXRL_RETURN_IF_ERROR(ValidateRunConfig(run_config));
  CTXRL_ASSIGN_OR_RETURN(rl::AgentFactory make_agent, MakeAgentFactory(run_config));

  rl::TrainerOptions options;
  options.env = absl::GetFlag(FLAGS_env);
  options.schedule = run_config.schedule();
  options.evaluation = run_config.evaluation();
  options.execution = run_config.execution();
  options.make_agent = make_agent;
  options.config_text = TextProtoString(run_config);
  options.config_key = &RunConfigKey;
  options.method_label = absl::GetFlag(FLAGS_label);
  options.seed = static_cast<uint64_t>(absl::GetFlag(FLAGS_seed));
  options.show_progress = absl::GetFlag(FLAGS_progress);
  if (!absl::GetFlag(FLAGS_train_context).empty()) {
    CTXRL_ASSIGN_OR_RETURN(envs::Context context,
                           envs::ParseContext(absl::GetFlag(FLAGS_train_context)));
    options.train_contexts = {context};
    options.evaluate_eval_sets = false;
  }
  const std::string out = absl::GetFlag(FLAGS_out);
  if (!out.empty()) {
    // checkpoints go one level down: the results directory holds run results only (the
    // trainer makes the directory once the run is under way)
    const std::string checkpoints = absl::StrCat(out, "/checkpoints");
    const std::string stem = absl::StrCat(
        checkpoints, "/",
        results::RunFileStem(options.env, paper_name, static_cast<int64_t>(options.seed)));
    options.checkpoint_path = absl::StrCat(stem, ".checkpoint");
    options.state_path = absl::StrCat(stem, ".state");
    // the training diagnostics beside them (docs/experiments.md, "Training diagnostics")
    options.diagnostics_path = absl::StrCat(
        out, "/metrics/",
        results::RunFileStem(options.env, paper_name, static_cast<int64_t>(options.seed)),
        ".csv");
    options.resume = absl::GetFlag(FLAGS_resume);
    options.pause_at_step = absl::GetFlag(FLAGS_pause_at_step);
  }

  std::fputs(RunBanner(options, method, paper_name, out).c_str(), stderr);

  results::RunResult partial;
  absl::StatusOr<results::RunResult> result = rl::Train(options, &partial);
  if (!result.ok()) {
    // keep what the run produced (complete = false: aggregation reports it as partial)
    if (!out.empty() && partial.evaluations_size() > 0) {
      absl::StatusOr<std::string> path = results::WriteRunResultToDir(partial, out);
      if (path.ok()) std::fprintf(stderr, "partial results written to %s\n", path->c_str());
    }
    if (!options.checkpoint_path.empty() && std::filesystem::exists(options.checkpoint_path)) {
      std::fprintf(stderr, "checkpoint of the last evaluation (step %lld) kept at %s\n",
                   static_cast<long long>(partial.evaluations_size() > 0
                                              ? partial.evaluations().rbegin()->step()
                                              : 0),
                   options.checkpoint_path.c_str());
    }
    return result.status();
  }
  std::printf("%s", rl::ResultTable(*result).c_str());
  std::printf("wall time %.1f s\n", result->wall_time_seconds());
  if (!out.empty()) {
    CTXRL_ASSIGN_OR_RETURN(std::string path, results::WriteRunResultToDir(*result, out));
    std::printf("wrote %s\n", path.c_str());
    // the result is on disk: the resumable state has served its purpose
    CTXRL_RETURN_IF_ERROR(rl::RemoveRunState(options.state_path));
  }
  return absl::OkStatus();
}

}  // namespace
}  // namespace ctxrl::contextual

int main(int argc, char** argv) {
  return ctxrl::RunMain(argc, argv, "train",
                        "trains a method on an env's training contexts and scores it zero-shot on "
                        "train, eval_in and eval_out; usage: train [--env=di] [--method=dr] "
                        "[--steps=N] [--seed=S] [--out=DIR] [--config='schedule { total_steps: N } ...']",
                        ctxrl::contextual::Run);
}
