// The paper's context-representation experiment (§5.5, Figures 3, 9, 10) as one command: DMA
// and DMA* trained on cartpole with a small handcrafted set of contexts (pole length × the
// ±1 actuator factor), then their z at evaluation, per context, in a t-SNE figure and the
// linear-probe R² of z → true context (paper: DMA* 92 %, DMA 83 %).
//
//   bazel run -c opt //eval:representation_experiment -- --out=/tmp/representation
//       [--steps=100000] [--seed=0] [--jobs=2] [--lengths=0.3,0.55,0.85]
//
// Writes OUT/runs/ (one RunResult per method) and OUT/report/ (//eval:aggregate's tables,
// representation.md with the R² of each method, tsne_cartpole.png). Each run evaluates once at
// the end (and at step 0), recording z at every step of the first episode of every context
// (1 000 encodings per context, as the paper's figure). --jobs=2 trains both at once, one core
// each. docs/experiments.md.
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "base/command_line.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "base/text_proto.h"
#include "contextual/run_config.h"
#include "contextual/run_config.pb.h"
#include "contextual/registry.h"
#include "envs/env.h"
#include "eval/figures.h"
#include "eval/report.h"
#include "results/results_io.h"
#include "rl/trainer.h"

ABSL_FLAG(std::string, out, "", "output directory (required): OUT/runs and OUT/report");
ABSL_FLAG(int64_t, steps, 100000, "training vector steps of each method (the paper: 100 000)");
ABSL_FLAG(int64_t, seed, 0, "run seed");
ABSL_FLAG(int, jobs, 2, "methods trained at once (1 or 2), one core each");
ABSL_FLAG(std::string, lengths, "0.3,0.55,0.85",
          "pole lengths of the handcrafted contexts, each with action factor -1 and +1");
ABSL_FLAG(std::string, python, "/usr/bin/python3", "interpreter for the figures");

namespace ctxrl::eval {
namespace {

absl::StatusOr<std::vector<envs::Context>> HandcraftedContexts() {
  std::vector<envs::Context> contexts;
  for (absl::string_view text : absl::StrSplit(absl::GetFlag(FLAGS_lengths), ',')) {
    double length = 0;
    if (!absl::SimpleAtod(text, &length) || !(length > 0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("--lengths: '", text, "' is not a positive number"));
    }
    for (double factor : {-1.0, 1.0}) {
      envs::Context context;
      context.values = {{"length", length}, {"action_factor", factor}};
      contexts.push_back(context);
    }
  }
  return contexts;
}

absl::StatusOr<rl::TrainerOptions> Options(const std::string& method,
                                           const std::vector<envs::Context>& contexts) {
  CTXRL_ASSIGN_OR_RETURN(contextual::RunConfig config, contextual::MethodPreset(method));
  config.mutable_schedule()->set_total_steps(absl::GetFlag(FLAGS_steps));
  config.mutable_evaluation()->set_every(absl::GetFlag(FLAGS_steps));
  config.mutable_evaluation()->set_episodes(1);
  config.mutable_evaluation()->set_representation_stride(1);
  CTXRL_ASSIGN_OR_RETURN(rl::AgentFactory make, contextual::MakeAgentFactory(config));
  rl::TrainerOptions options;
  options.env = "cartpole";
  options.schedule = config.schedule();
  options.evaluation = config.evaluation();
  options.execution = config.execution();
  options.make_agent = make;
  options.config_text = TextProtoString(config);
  options.config_key = &contextual::RunConfigKey;
  options.seed = static_cast<uint64_t>(absl::GetFlag(FLAGS_seed));
  options.train_contexts = contexts;
  options.evaluate_eval_sets = true;
  options.progress_label = method;  // both runs print on the same stderr
  return options;
}

absl::Status Run(const char* argv0) {
  const std::string out = CommandLinePath(absl::GetFlag(FLAGS_out));
  if (out.empty()) return absl::InvalidArgumentError("--out is required");
  const int jobs = absl::GetFlag(FLAGS_jobs);
  if (jobs != 1 && jobs != 2) {
    return absl::InvalidArgumentError(absl::StrCat("--jobs=", jobs, "; expected 1 or 2"));
  }
  CTXRL_ASSIGN_OR_RETURN(const std::vector<envs::Context> contexts, HandcraftedContexts());
  const std::string runs_dir = absl::StrCat(out, "/runs"),
                    report_dir = absl::StrCat(out, "/report");
  CTXRL_RETURN_IF_ERROR(MakeDirectories(runs_dir));
  CTXRL_RETURN_IF_ERROR(MakeDirectories(report_dir));

  const std::vector<std::string> methods = {"dma", "dma_star"};
  std::vector<rl::TrainerOptions> options;
  for (const std::string& method : methods) {
    CTXRL_ASSIGN_OR_RETURN(rl::TrainerOptions o, Options(method, contexts));
    options.push_back(o);
  }
  std::vector<absl::StatusOr<results::RunResult>> runs(methods.size(),
                                                       absl::UnknownError("not run"));
  const auto train = [&](size_t i) {
    std::fprintf(stderr, "training %s on %zu cartpole contexts for %lld steps\n",
                 methods[i].c_str(), contexts.size(),
                 static_cast<long long>(absl::GetFlag(FLAGS_steps)));
    runs[i] = rl::Train(options[i]);
  };
  if (jobs == 2) {
    std::thread other(train, 1);
    train(0);
    other.join();
  } else {
    for (size_t i = 0; i < methods.size(); ++i) train(i);
  }
  std::vector<results::RunResult> complete;
  for (size_t i = 0; i < methods.size(); ++i) {
    if (!runs[i].ok()) {
      return absl::Status(runs[i].status().code(),
                          absl::StrCat(methods[i], ": ", runs[i].status().message()));
    }
    std::printf("%s", rl::ResultTable(*runs[i]).c_str());
    CTXRL_ASSIGN_OR_RETURN(std::string path, results::WriteRunResultToDir(*runs[i], runs_dir));
    std::printf("wrote %s\n", path.c_str());
    complete.push_back(*runs[i]);
  }

  ReportOptions report_options;
  report_options.tsne_max_points = 6000;  // 1 000 per context of the default 6
  CTXRL_ASSIGN_OR_RETURN(Report report, BuildReport(complete, report_options));
  CTXRL_RETURN_IF_ERROR(WriteReport(report, report_dir));
  for (const auto& probe : report.probes) {
    std::vector<std::string> dimensions;
    for (size_t d = 0; d < probe.context_names.size(); ++d) {
      dimensions.push_back(absl::StrFormat("%s %.1f %%", probe.context_names[d],
                                           100.0 * probe.r2_per_context[d]));
    }
    std::printf("linear probe z -> true context on the trained contexts: %s R^2 = %.1f %% (%s)\n",
                probe.method.c_str(), 100.0 * probe.r2_mean,
                absl::StrJoin(dimensions, ", ").c_str());
  }
  CTXRL_RETURN_IF_ERROR(DrawFigures(argv0, report_dir, absl::GetFlag(FLAGS_python)));
  std::printf("report and figures in %s\n", report_dir.c_str());
  return absl::OkStatus();
}

}  // namespace
}  // namespace ctxrl::eval

int main(int argc, char** argv) {
  return ctxrl::RunMain(argc, argv, "representation_experiment",
                        "trains DMA and DMA* on handcrafted cartpole contexts and reports their "
                        "z (t-SNE, linear-probe R^2; paper section 5.5); usage: "
                        "representation_experiment --out=DIR [--steps=100000] [--jobs=2]",
                        [argv] { return ctxrl::eval::Run(argv[0]); });
}
